"""What the agent measures of the source, as YAML variants of ``source.field``:

* ``!Quadratic {q}`` (the default): y = f0 = sum_i q_i (p_i - p_s,i)^2; ``q`` empty takes ``source.q``;
* ``!Gaussian {peak, sigma}``: y = peak exp(-r2 / (2 sigma^2)), f0 = -2 sigma^2 log(y / peak);
* ``!InverseSquare {intensity, floor}`` (light): y = intensity / (r2 + floor), f0 = intensity / y - floor;
* ``!LogDistance {p0_dbm, exponent, d0, shadowing_db, correlation_m, seed}`` (RSSI):
  y = p0 - 10 n log10(sqrt(r2 + d0^2) / d0) + S(p), f0 = d0^2 (10^((p0 - y) / (5 n)) - 1);

r2 = |p - p_s(t)|^2. Each non-quadratic field takes ``estimate: {name: value}``: the agent's values of some of
its parameters in its transform (the others: the truth); with the truth and no shadowing f0 = r2 exactly.
Each spec builds its ``model.source_fields`` field (``build(n)``) and lists its problems (``problems()``).
"""


import dataclasses
import math

from ..model.source_fields import GaussianField, InverseSquareField, LogDistanceField, QuadraticField, Shadowing

__all__ = ["FieldSpec", "Gaussian", "InverseSquare", "LogDistance", "Quadratic"]

MAX_VALUE = 1e6  # our choice: the largest magnitude of a field's parameter


def _finite(name, v, lo=None, positive=False) -> list[tuple[str, str]]:
    if not math.isfinite(v) or abs(v) > MAX_VALUE:
        return [(name, f"must be finite and at most {MAX_VALUE:g} in magnitude, got {v:g}")]
    if positive and not v > 0:
        return [(name, f"must be positive, got {v:g}")]
    if lo is not None and v < lo:
        return [(name, f"must be at least {lo:g}, got {v:g}")]
    return []


def _estimates(spec, positive: tuple) -> list[tuple[str, str]]:
    names = [f.name for f in dataclasses.fields(spec) if f.name not in ("estimate",) + spec.NOT_ESTIMATED]
    out = []
    for key, v in spec.estimate.items():
        if key not in names:
            out.append((f"estimate.{key}", "not a parameter the agent estimates; one of " + ", ".join(names)))
        else:
            out += _finite(f"estimate.{key}", v, positive=key in positive)
    return out


def _est(spec, key):
    return float(spec.estimate.get(key, getattr(spec, key)))


@dataclasses.dataclass
class Quadratic:
    """y = f0 = sum_i q_i (p_i - p_s,i)^2 (the paper's); ``q`` empty: ``source.q``."""

    q: list[float] = dataclasses.field(default_factory=list)
    NOT_ESTIMATED = ()

    def build(self, n: int):
        """None: the SourceField's own quadratic of q (the field is y = f0 itself)."""
        return None

    def problems(self) -> list[tuple[str, str]]:
        return [p for i, v in enumerate(self.q) for p in _finite(f"q[{i}]", v, positive=True)]


@dataclasses.dataclass
class Gaussian:
    """y = peak exp(-|p - p_s|^2 / (2 sigma^2)); the agent's f0 = -2 sigma_e^2 log(y / peak_e)."""

    peak: float = 1.0
    sigma: float = 1.0
    estimate: dict[str, float] = dataclasses.field(default_factory=dict)
    NOT_ESTIMATED = ()

    def build(self, n: int) -> GaussianField:
        return GaussianField(self.peak, self.sigma, _est(self, "peak"), _est(self, "sigma"))

    def problems(self) -> list[tuple[str, str]]:
        return (_finite("peak", self.peak, positive=True) + _finite("sigma", self.sigma, positive=True)
                + _estimates(self, ("peak", "sigma")))


@dataclasses.dataclass
class InverseSquare:
    """y = intensity / (|p - p_s|^2 + floor) (light); the agent's f0 = intensity_e / y - floor_e."""

    intensity: float = 1.0
    floor: float = 0.01  # [m^2]
    estimate: dict[str, float] = dataclasses.field(default_factory=dict)
    NOT_ESTIMATED = ()

    def build(self, n: int) -> InverseSquareField:
        return InverseSquareField(self.intensity, self.floor, _est(self, "intensity"), _est(self, "floor"))

    def problems(self) -> list[tuple[str, str]]:
        return (_finite("intensity", self.intensity, positive=True) + _finite("floor", self.floor, positive=True)
                + _estimates(self, ("intensity", "floor")))


@dataclasses.dataclass
class LogDistance:
    """RSSI [dBm]: y = p0 - 10 n log10(sqrt(d^2 + d0^2) / d0) + S(p), S the shadowing (std ``shadowing_db``,
    Gaussian correlation of length ``correlation_m``, drawn from ``seed``); the agent's
    f0 = d0_e^2 (10^((p0_e - y) / (5 n_e)) - 1)."""

    p0_dbm: float = -40.0
    exponent: float = 2.0
    d0: float = 1.0
    shadowing_db: float = 0.0
    correlation_m: float = 1.0
    seed: int = 0
    estimate: dict[str, float] = dataclasses.field(default_factory=dict)
    NOT_ESTIMATED = ("shadowing_db", "correlation_m", "seed")

    def build(self, n: int) -> LogDistanceField:
        shadowing = (Shadowing.draw(self.shadowing_db, self.correlation_m, self.seed, n)
                     if self.shadowing_db > 0 else None)
        return LogDistanceField(self.p0_dbm, self.exponent, self.d0, _est(self, "p0_dbm"), _est(self, "exponent"),
                                _est(self, "d0"), shadowing)

    def problems(self) -> list[tuple[str, str]]:
        out = (_finite("p0_dbm", self.p0_dbm) + _finite("exponent", self.exponent, positive=True)
               + _finite("d0", self.d0, positive=True) + _finite("shadowing_db", self.shadowing_db, lo=0.0)
               + _finite("correlation_m", self.correlation_m, positive=True)
               + _estimates(self, ("exponent", "d0")))
        if not 0 <= self.seed < 2**32:
            out.append(("seed", f"must be from 0 to 2^32 - 1, got {self.seed}"))
        return out


FieldSpec = Quadratic | Gaussian | InverseSquare | LogDistance
