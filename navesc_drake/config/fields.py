"""What the agent measures of the source, as YAML variants of ``source.field``:

* ``!Quadratic {q}`` (the default): y = f0 = sum_i q_i (p_i - p_s,i)^2; ``q`` empty takes ``source.q``;
* ``!Gaussian {peak, sigma}``: y = peak exp(-r2 / (2 sigma^2)), f0 = -2 sigma^2 log(y / peak);
* ``!InverseSquare {intensity, floor}`` (light): y = intensity / (r2 + floor), f0 = intensity / y - floor;
* ``!LogDistance {p0_dbm, exponent, d0, shadowing_db, correlation_m, seed, margin}`` (RSSI):
  y = p0 - 10 n log10(sqrt(r2 + d0^2) / d0) + S(p), f0 = d0^2 (10^((p0 + m - y) / (5 n)) - 1), with the
  agent's margin m = ``margin`` x ``shadowing_db`` on the RSSI at the source;

* ``!Plume {rate, diffusivity, wind, size, floor}`` (a gas in a wind): y = Q / (4 pi K r_e) exp(-a (r_e - s)) + b,
  r_e = sqrt(r2 + size^2), s the downwind distance, a = |wind| / (2 K); f0 = size^2 ((Y / (y - b))^2 - 1);

r2 = |p - p_s(t)|^2. Each non-quadratic field takes ``estimate: {name: value}``: the agent's values of some of
its parameters in its transform (the others: the truth); with the truth and no shadowing f0 = r2 exactly.
Each spec builds its ``model.source_fields`` field (``build(n)``) and lists its problems (``problems()``).
"""


import dataclasses
import math

from ..model.source_fields import (GaussianField, InverseSquareField, LogDistanceField, PlumeField, QuadraticField,
                                   Shadowing)
from .rules import SEED

__all__ = ["FieldSpec", "Gaussian", "InverseSquare", "LogDistance", "Plume", "Quadratic"]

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
    f0 = d0_e^2 (10^((p0_e + m - y) / (5 n_e)) - 1), m = ``margin`` x ``shadowing_db`` [dB].

    The margin is the agent's allowance for the shadowing: it takes the RSSI at the source to be up to m above
    p0_e. Wherever S(p) <= m, f0 >= r2 (with the other estimates the truth), so the obstacles' barrier in phi
    is at least the unshadowed one's; with m = 0, f0 = max(g, 0) is zero wherever the shadowing beats the path
    loss, and phi = 0 there up to an obstacle's boundary if that set reaches one. The price: f0 at the source
    is d0^2 (10^((m - S) / (5 n)) - 1) > 0, which moves phi's minimum off the source."""

    p0_dbm: float = -40.0
    exponent: float = 2.0
    d0: float = 1.0
    shadowing_db: float = 0.0
    correlation_m: float = 1.0
    seed: int = 0
    margin: float = 0.0
    estimate: dict[str, float] = dataclasses.field(default_factory=dict)
    NOT_ESTIMATED = ("shadowing_db", "correlation_m", "seed", "margin")

    def build(self, n: int) -> LogDistanceField:
        shadowing = (Shadowing.draw(self.shadowing_db, self.correlation_m, self.seed, n)
                     if self.shadowing_db > 0 else None)
        return LogDistanceField(self.p0_dbm, self.exponent, self.d0,
                                _est(self, "p0_dbm") + self.margin * self.shadowing_db, _est(self, "exponent"),
                                _est(self, "d0"), shadowing)

    def problems(self) -> list[tuple[str, str]]:
        return (_finite("p0_dbm", self.p0_dbm) + _finite("exponent", self.exponent, positive=True)
                + _finite("d0", self.d0, positive=True) + _finite("shadowing_db", self.shadowing_db, lo=0.0)
                + _finite("correlation_m", self.correlation_m, positive=True)
                + _finite("margin", self.margin, lo=0.0) + _estimates(self, ("exponent", "d0"))
                + SEED("seed", self.seed))


@dataclasses.dataclass
class Plume:
    """A point source of ``rate`` Q in a uniform ``wind`` [m/s] with eddy ``diffusivity`` K [m^2/s], of
    ``size`` d0 [m], over a background ``floor`` b: y = Q / (4 pi K r_e) exp(-a (r_e - s)) + b, the steady
    advection-diffusion solution (``model.source_fields.PlumeField``); the agent's
    f0 = d0^2 ((Y_e / (y - b_e))^2 - 1), Y_e its estimate of the plume's peak above the floor."""

    rate: float = 1.0
    diffusivity: float = 0.5
    wind: list[float] = dataclasses.field(default_factory=lambda: [1.0, 0.0])
    size: float = 0.1
    floor: float = 1e-6
    estimate: dict[str, float] = dataclasses.field(default_factory=dict)
    NOT_ESTIMATED = ("diffusivity", "wind", "size")

    def build(self, n: int) -> PlumeField:
        return PlumeField(self.rate, self.diffusivity, tuple(float(v) for v in self.wind), self.size, self.floor,
                          _est(self, "rate"), _est(self, "floor"))

    def problems(self) -> list[tuple[str, str]]:
        out = (_finite("rate", self.rate, positive=True) + _finite("diffusivity", self.diffusivity, positive=True)
               + _finite("size", self.size, positive=True) + _finite("floor", self.floor, lo=0.0)
               + [p for i, v in enumerate(self.wind) for p in _finite(f"wind[{i}]", v)]
               + _estimates(self, ("rate",)))
        if not out and self.estimate.get("floor", 0.0) < 0.0:
            out.append(("estimate.floor", f"must be at least 0, got {self.estimate['floor']:g}"))
        return out


FieldSpec = Quadratic | Gaussian | InverseSquare | LogDistance | Plume
