"""What the sensor does to the measured y before the agent's transform f0 = g(y): ``source.sensor``, a list
of YAML variants applied in order (after the additive noise of ``source.noise_std``),

* ``!SampleHold {period}``: y sampled every ``period`` seconds and held in between (a zero-order hold);
* ``!Quantized {step}``: y -> step floor(y / step + 1/2), e.g. an RSSI in whole dBm (step 1);
* ``!Dropout {probability, seed}``: each sample lost with ``probability``, the last value held (seeded);
* ``!Latency {delay}``: y delayed by ``delay`` seconds, a whole number of sample periods.

The chain is sampled: it holds exactly one ``!SampleHold``, whose period is every other model's sample
period; ``!Dropout`` and ``!Latency`` act per sample and come after it; ``!Quantized`` may stand before it
or after it (rounding commutes with sampling), but never without it: a rounded continuous measurement
would jump inside the integrator's steps. An empty list (the default) is today's sensor, the Diagram
unchanged. Each spec lists its problems (``problems()``) and builds its LeafSystem
(``system(period, initial)``, ``systems.sensing``).
"""

import dataclasses
import math

from ..systems.sensing.dropout import Dropout as DropoutSystem
from ..systems.sensing.latency import Latency as LatencySystem
from ..systems.sensing.quantizer import Quantizer
from ..systems.sensing.sample_hold import SampleHold as SampleHoldSystem
from .rules import SEED, Rules, rule

__all__ = ["Dropout", "Latency", "Quantized", "SampleHold", "SensorSpec", "chain_problems", "sample_period"]

MAX_STEP = 1e6  # our choice: the largest quantisation step, in the units of y
MIN_PERIOD = 1e-5  # our choice [s]: the shortest sample period
MAX_LATENCY_SAMPLES = 1000  # our choice: the longest shift register
DELAY_TOL = 1e-9  # our choice: how close delay / period must be to a whole number


def _positive(high):
    """The rule of a positive finite value at most ``high``."""
    def check(name, v) -> list[tuple[str, str]]:
        if not (math.isfinite(v) and v > 0):
            return [(name, f"must be positive and finite, got {v:g}")]
        return [(name, f"must be at most {high:g}, got {v:g}")] if v > high else []
    return check


@dataclasses.dataclass
class SampleHold:
    """y sampled every ``period`` seconds, held in between."""

    period: float = 0.01  # [s]

    def problems(self) -> list[tuple[str, str]]:
        out = _positive(1e3)("period", self.period)
        if not out and self.period < MIN_PERIOD:
            out.append(("period", f"must be at least {MIN_PERIOD:g} s, got {self.period:g}"))
        return out

    def system(self, period: float, initial: float):
        return SampleHoldSystem(self.period, initial)


@dataclasses.dataclass
class Quantized(Rules):
    """y rounded to the nearest multiple of ``step``."""

    step: float = 1.0
    RULES = ((("step",), _positive(MAX_STEP)),)

    def system(self, period: float, initial: float):
        return Quantizer(self.step)


@dataclasses.dataclass
class Dropout(Rules):
    """Each sample lost with ``probability``, the last value that arrived held; drawn from ``seed``."""

    probability: float = 0.1
    seed: int = 0
    RULES = ((("probability",), rule(lambda p: math.isfinite(p) and 0.0 <= p < 1.0,
                                     "must be from 0 to below 1, got {v:g}")),
             (("seed",), SEED))

    def system(self, period: float, initial: float):
        return DropoutSystem(self.probability, period, self.seed, initial)


@dataclasses.dataclass
class Latency(Rules):
    """y delayed by ``delay`` seconds (a whole number of sample periods)."""

    delay: float = 0.01  # [s]
    RULES = ((("delay",), _positive(1e3)),)

    def samples(self, period: float) -> int:
        return int(round(self.delay / period))

    def system(self, period: float, initial: float):
        return LatencySystem(self.samples(period), period, initial)


SensorSpec = SampleHold | Quantized | Dropout | Latency

_PER_SAMPLE = (Dropout, Latency)


def sample_period(chain) -> float | None:
    """The period of the chain's SampleHold (None for an empty chain)."""
    holds = [m for m in chain if isinstance(m, SampleHold)]
    return holds[0].period if holds else None


def chain_problems(chain) -> list[tuple[str, str]]:
    """(field under ``source``, problem): each model's own, then the chain's order."""
    out = [(f"sensor[{i}].{f}", p) for i, m in enumerate(chain) for f, p in m.problems()]
    if out or not chain:
        return out
    holds = [i for i, m in enumerate(chain) if isinstance(m, SampleHold)]
    if len(holds) != 1:
        return [("sensor", f"needs exactly one !SampleHold (the sample rate of the chain), got {len(holds)}")]
    period = chain[holds[0]].period
    for i, m in enumerate(chain):
        if isinstance(m, _PER_SAMPLE) and i < holds[0]:
            out.append((f"sensor[{i}]", f"!{type(m).__name__} acts per sample: put it after the !SampleHold"))
        if isinstance(m, Latency):
            n = m.delay / period
            if abs(n - round(n)) > DELAY_TOL * max(1.0, n) or round(n) < 1:
                out.append((f"sensor[{i}].delay", f"must be a whole number (>= 1) of sample periods "
                                                  f"({period:g} s), got {m.delay:g} s"))
            elif round(n) > MAX_LATENCY_SAMPLES:
                out.append((f"sensor[{i}].delay", f"at most {MAX_LATENCY_SAMPLES} sample periods, got {round(n)}"))
    return out
