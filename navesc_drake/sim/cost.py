"""How long a run will take, predicted before it starts, and the field that makes it long.

The integrator's steps are at least the largest of what each setting forces: duration / max_step_size;
about 8 error-controlled steps a dither period (2 pi / omega); a step per noise sample (duration /
noise_period) with measurement noise; a step per sensor sample with a sensor chain; the wheels' first-order lag (an explicit Runge-Kutta step stays
stable up to about 3 time constants); a step per logged sample (duration / log_period) where loggers
publish (the modular and compiled paths); sample_ratio steps a period for the sampled ESC. A step costs a
base and a share per obstacle, by implementation; the fast and compiled paths first build the loop's
symbolic form, whose cost grows with the square of the obstacle count (the product beta of n factors).

The costs are our measurements on a 2-core machine, in order of magnitude: the prediction says whether a
run takes seconds, minutes or hours, not its wall time to the second.
"""

from __future__ import annotations

import dataclasses
import math

from ..config.sensors import sample_period

__all__ = ["LONG_RUN_S", "Estimate", "predict_wall_time"]

LONG_RUN_S = 60.0  # our choice: a run predicted to take a minute or more says so when it starts
STEPS_PER_PERIOD = 8.0  # measured: RK5 at the default accuracy takes about 8 steps a dither period
STABLE_STEP_LAGS = 3.0  # RK5's stability interval on a first-order lag is about 3.3 time constants; 3, rounded
# measured: seconds a step, (base, per obstacle), by implementation; a wheeled robot's fast path costs more
STEP_COST = {"fast": (3.5e-5, 1.5e-6), "modular": (8e-4, 1.7e-5)}
WHEELED_FAST_STEP = 2e-4  # measured [s]
SETUP_PER_OBSTACLE_SQUARED = 4e-5  # measured [s]: building the symbolic loop, 10 s for 500 obstacles


@dataclasses.dataclass(frozen=True)
class Estimate:
    """A predicted wall time, the field that dominates it, and why (the steps it forces)."""

    seconds: float
    field: str
    reason: str

    def shown(self) -> str:
        """'about 40 s', 'about 7 min', 'about 3 h' (seconds below 2 min, minutes below 2 h: our choice)."""
        s = self.seconds
        if s < 120:
            return f"about {s:.0f} s"
        if s < 7200:
            return f"about {s / 60:.0f} min"
        return f"about {s / 3600:.0f} h"


def _step_drivers(sc, duration: float, used: str) -> list[tuple[float, str, str]]:
    """(steps, field, how) for everything that forces steps."""
    sim, e = sc.simulator, sc.esc
    periods = duration * e.omega / (2.0 * math.pi)
    out = [(duration / sim.max_step_size, "simulator.max_step_size",
            f"duration / simulator.max_step_size = {duration:g} / {sim.max_step_size:g}"),
           (STEPS_PER_PERIOD * periods, "duration", f"{periods:.3g} dither periods of about {STEPS_PER_PERIOD:g} steps")]
    if sc.source.noise_std > 0:
        out.append((duration / sc.source.noise_period, "source.noise_period",
                    f"a step per noise sample: duration / source.noise_period = {duration:g} / {sc.source.noise_period:g}"))
    if sc.source.sensor:
        period = sample_period(sc.source.sensor)
        out.append((duration / period, "source.sensor", f"a step per sensor sample: duration / the !SampleHold's "
                                                        f"period = {duration:g} / {period:g}"))
    tau = getattr(sc.robot, "time_constant", None)
    if tau:
        out.append((duration / (STABLE_STEP_LAGS * tau), "robot.time_constant",
                    f"steps of at most {STABLE_STEP_LAGS:g} robot.time_constant = {STABLE_STEP_LAGS * tau:g} s"))
    if used != "fast":
        out.append((duration / sc.log_period, "log_period",
                    f"a step per logged sample: duration / log_period = {duration:g} / {sc.log_period:g}"))
    if e.is_discrete:
        out.append((periods * e.loop.sample_ratio, "esc.loop.sample_ratio",
                    f"{periods:.3g} dither periods of esc.loop.sample_ratio = {e.loop.sample_ratio:g} samples"))
    return out


def predict_wall_time(scenario, duration: float | None = None, implementation: str = "fast",
                      with_averaged: bool = False) -> Estimate:
    """The predicted wall time of ``simulate(scenario, duration, implementation)`` (or of the side-by-side run
    with ``with_averaged``), the field that makes it long, and why."""
    from .simulation import implementation_for

    duration = scenario.duration if duration is None else float(duration)
    used = implementation_for(scenario, implementation)
    n = len(scenario.world.obstacles)
    steps, field, how = max(_step_drivers(scenario, duration, used))
    base, per_obstacle = STEP_COST[used]
    if used == "fast" and scenario.is_wheeled:
        base = WHEELED_FAST_STEP
    stepping = steps * (base + per_obstacle * n)
    setup = SETUP_PER_OBSTACLE_SQUARED * n * n if used != "modular" else 0.0
    if setup > stepping:
        return Estimate(setup + stepping, "world.obstacles", f"building the loop for {n} obstacles")
    return Estimate(setup + stepping, field, f"{steps:.3g} integrator steps: {how}")
