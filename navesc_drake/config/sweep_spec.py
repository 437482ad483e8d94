"""Sweep specs: one scenario over seeded random worlds and a grid of parameters.

A spec (YAML, read like a scenario: checked against ``SweepSpec``, then pydrake's ``yaml_load_typed``)
names a base scenario, the random-world generator (``random_worlds``) and its seeds, and a grid: for each
grid field a list of values (empty: the base scenario's value). The runs are the Cartesian product of the
grid times the seeds::

    grid field   scenario field
    alpha        esc.alpha          omega   esc.omega       C      esc.C         h   esc.h
    k            navigation.k       noise   source.noise_std
    loop         esc.loop (!Paper {}, !Normalized {...}, ...)   speed  esc.loop.speed (normalized loops)
    k_policy     navigation.k_policy (!Fixed {}, !Increment {}, !Adaptive {...})
    k0_weight    navigation.k0_weight (phi_0's weight while k = 0)
    lidar_noise  detection.noise_std (the lidar's range noise; a base with detection: !Lidar only)
    field        source.field (!Quadratic {}, !LogDistance {...}, ...)
    shadowing_db, correlation_m, margin
                 source.field's (a !LogDistance field only: the shadowing's standard deviation [dB], its
                 correlation length [m], the agent's margin in standard deviations)
    sample_period, quantization, dropout, latency
                 source.sensor's (config.sensors): the !SampleHold's period [s], the !Quantized step (in the
                 units of y), the !Dropout probability, the !Latency delay [s]; each model is added to the
                 base's chain where it has none (a !SampleHold of 0.01 s first, if the chain has no hold),
                 and a value of 0 (quantization, dropout, latency) removes it

``field`` is applied before the three that set its parameters. Each world draws its own shadowing (the
field's seed is the world's seed) unless ``worlds.shadowing_per_world`` is false.
"""


import dataclasses
import itertools
import math
import os
import typing
from pathlib import Path

from ..errors import ScenarioError
from ..model.detection import Lidar
from ..model.k_policy import KPolicy
from .esc import LoopSpec
from .fields import FieldSpec, LogDistance, Plume
from .sensors import Dropout, Latency, Quantized, SampleHold
from .loading import bundled_scenarios, load_scenario, read_text, read_yaml
from .random_worlds import RandomWorldConfig, random_world
from .scenario import Scenario
from .validation import MAX_OBSTACLES, validate

MAX_RUNS = 100_000  # our choice: runs in one sweep (the run list and the rows stay a few MB)
WORKERS_PER_CORE = 4  # our choice: local processes a sweep may start per core (each loads Drake, about 0.3 GB)


def max_workers() -> int:
    """The most local processes a sweep may start on this machine."""
    return WORKERS_PER_CORE * (os.cpu_count() or 1)


__all__ = ["GRID_FIELDS", "MAX_RUNS", "WORKERS_PER_CORE", "GridConfig", "Sweep", "SweepSpec", "WorldsConfig", "apply", "field_label", "world_scenario",
           "bundled_sweeps", "load_sweep", "max_workers"]


@dataclasses.dataclass
class WorldsConfig:
    """Seeds ``first_seed`` .. ``first_seed + count - 1`` of the generator."""

    first_seed: int = 0
    count: int = 100
    generator: RandomWorldConfig = dataclasses.field(default_factory=RandomWorldConfig)
    shadowing_per_world: bool = True  # a !LogDistance field's shadowing seed is the world's seed
    wind_towards_start: bool = False  # a !Plume's wind turned to blow from the source towards the start


@dataclasses.dataclass
class GridConfig:
    """For each grid field a list of values (empty: the base scenario's value); see the module docstring."""

    alpha: list[float] = dataclasses.field(default_factory=list)
    omega: list[float] = dataclasses.field(default_factory=list)
    C: list[float] = dataclasses.field(default_factory=list)
    h: list[float] = dataclasses.field(default_factory=list)
    k: list[float] = dataclasses.field(default_factory=list)
    noise: list[float] = dataclasses.field(default_factory=list)
    loop: list[LoopSpec] = dataclasses.field(default_factory=list)
    speed: list[float] = dataclasses.field(default_factory=list)
    k_policy: list[KPolicy] = dataclasses.field(default_factory=list)
    k0_weight: list[float] = dataclasses.field(default_factory=list)
    lidar_noise: list[float] = dataclasses.field(default_factory=list)
    field: list[FieldSpec] = dataclasses.field(default_factory=list)
    shadowing_db: list[float] = dataclasses.field(default_factory=list)
    correlation_m: list[float] = dataclasses.field(default_factory=list)
    margin: list[float] = dataclasses.field(default_factory=list)
    sample_period: list[float] = dataclasses.field(default_factory=list)
    quantization: list[float] = dataclasses.field(default_factory=list)
    dropout: list[float] = dataclasses.field(default_factory=list)
    latency: list[float] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class SweepSpec:
    """A sweep: a base scenario, seeded random worlds, a grid, and where to run it."""

    name: str = "sweep"
    base: str = "particle_static"  # a bundled scenario, or a YAML path relative to the spec
    duration: float = 200.0  # simulated seconds per run
    worlds: WorldsConfig = dataclasses.field(default_factory=WorldsConfig)
    grid: GridConfig = dataclasses.field(default_factory=GridConfig)
    stop_when_reached: bool = False  # end each run once p_hat has stayed at the source (the base's reach_hold_s)
    workers: int = 0  # local processes; 0: one per core
    scheduler: str = ""  # a Dask scheduler address (tcp://host:port); empty: local processes


def _set_speed(sc: Scenario, v: float) -> None:
    if sc.esc.is_normalized:  # the speed cap exists only in a normalized loop
        sc.esc = dataclasses.replace(sc.esc, loop=dataclasses.replace(sc.esc.loop, speed=v))


def _set_lidar_noise(sc: Scenario, v: float) -> None:
    if isinstance(sc.detection, Lidar):  # a range noise exists only for a lidar (the grid check says so)
        sc.detection = dataclasses.replace(sc.detection, noise_std=v)


def _field_axis(name: str):
    """(how the grid field reads a !LogDistance field's parameter ``name``, how it sets a value)."""
    def set_value(sc: Scenario, v) -> None:
        if isinstance(sc.source.field, LogDistance):  # the grid check refuses these for other fields
            sc.source = dataclasses.replace(sc.source, field=dataclasses.replace(sc.source.field, **{name: v}))
    return (lambda sc: getattr(sc.source.field, name) if isinstance(sc.source.field, LogDistance) else None), set_value


_FIELD_AXES = ("shadowing_db", "correlation_m", "margin")  # a !LogDistance field's parameters


def field_label(field) -> str:
    """A source field as plain data: its tag and its fields (``LogDistance(p0_dbm=-40, ...)``)."""
    values = {k: v for k, v in dataclasses.asdict(field).items() if v not in ({}, [])}
    return type(field).__name__ + "(" + ", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                                                  for k, v in values.items()) + ")"


def loop_label(loop) -> str:
    """A variant (loop or k policy) as plain data: its name, and its fields where it has any
    (``normalized(speed=0.2, speed_filter=4)``)."""
    def shown(v) -> str:  # a number in %g, true/false as YAML writes them, a name (or None) as it is
        return str(v).lower() if isinstance(v, bool) else format(v, "g") if isinstance(v, (int, float)) else str(v)
    fields = dataclasses.asdict(loop)
    return loop.name + ("(" + ", ".join(f"{k}={shown(v)}" for k, v in fields.items()) + ")" if fields else "")


DEFAULT_HOLD_S = 0.01  # our choice: the sample period a sensor axis gives a chain with no !SampleHold [s]
_SENSOR_AXES = {"sample_period": (SampleHold, "period"), "quantization": (Quantized, "step"),
                "dropout": (Dropout, "probability"), "latency": (Latency, "delay")}


def _sensor_axis(key: str):
    """(how the grid field reads the sensor chain's value ``key``, how it sets a value)."""
    kind, name = _SENSOR_AXES[key]

    def value(sc: Scenario):
        found = [getattr(m, name) for m in sc.source.sensor if isinstance(m, kind)]
        return found[0] if found else (None if kind is SampleHold else 0.0)

    def set_value(sc: Scenario, v) -> None:
        chain = list(sc.source.sensor)
        if not any(isinstance(m, SampleHold) for m in chain):
            chain.insert(0, SampleHold(DEFAULT_HOLD_S))
        at = [i for i, m in enumerate(chain) if isinstance(m, kind)]
        if v == 0 and kind is not SampleHold:
            chain = [m for m in chain if not isinstance(m, kind)]
        elif at:
            chain[at[0]] = dataclasses.replace(chain[at[0]], **{name: v})
        else:
            chain.append(kind(**{name: v}))
        sc.source = dataclasses.replace(sc.source, sensor=chain)
    return value, set_value


def _setter(section: str, field: str):
    def set_value(sc: Scenario, v) -> None:
        setattr(sc, section, dataclasses.replace(getattr(sc, section), **{field: v}))
    return set_value


# grid field -> (its value in a scenario, as plain data; how it sets a value); ``loop`` is applied before ``speed``
GRID_FIELDS = {
    "alpha": (lambda sc: sc.esc.alpha, _setter("esc", "alpha")),
    "omega": (lambda sc: sc.esc.omega, _setter("esc", "omega")),
    "C": (lambda sc: sc.esc.C, _setter("esc", "C")),
    "h": (lambda sc: sc.esc.h, _setter("esc", "h")),
    "k": (lambda sc: sc.navigation.k, _setter("navigation", "k")),
    "noise": (lambda sc: sc.source.noise_std, _setter("source", "noise_std")),
    "loop": (lambda sc: loop_label(sc.esc.loop), _setter("esc", "loop")),
    "speed": (lambda sc: getattr(sc.esc.loop, "speed", None), _set_speed),
    "k_policy": (lambda sc: loop_label(sc.navigation.k_policy), _setter("navigation", "k_policy")),
    "k0_weight": (lambda sc: sc.navigation.k0_weight, _setter("navigation", "k0_weight")),
    "lidar_noise": (lambda sc: sc.detection.noise_std if isinstance(sc.detection, Lidar) else None, _set_lidar_noise),
    "field": (lambda sc: field_label(sc.source.field), _setter("source", "field")),
    **{key: _field_axis(key) for key in _FIELD_AXES},
    **{key: _sensor_axis(key) for key in _SENSOR_AXES},
}


def grid_value(params: dict, base: Scenario, key: str):
    """The value of grid field ``key`` at a grid point, as plain data (a loop by its label; a speed only
    where the point's loop has one, else None)."""
    if key == "speed":
        loop = params.get("loop", base.esc.loop)
        return None if not loop.normalized else params.get("speed", loop.speed)
    if key in _SENSOR_AXES:  # the chain the point's sensor values make of the base's
        return GRID_FIELDS[key][0](apply(base, {k: v for k, v in params.items() if k in _SENSOR_AXES}))
    if key in _FIELD_AXES:
        field = params.get("field", base.source.field)
        return None if not isinstance(field, LogDistance) else params.get(key, getattr(field, key))
    if key in params:
        v = params[key]
        return loop_label(v) if key in ("loop", "k_policy") else field_label(v) if key == "field" else v
    return GRID_FIELDS[key][0](base)


def apply(base: Scenario, params: dict) -> Scenario:
    """``base`` with the grid values ``params`` ({grid field: value}) set."""
    sc = dataclasses.replace(base)
    for key in GRID_FIELDS:
        if key in params:
            GRID_FIELDS[key][1](sc, params[key])
    return sc


def world_scenario(base: Scenario, params: dict, generator: RandomWorldConfig, seed: int, duration: float,
                   stop_when_reached: bool = False, shadowing_per_world: bool = True,
                   wind_towards_start: bool = False) -> Scenario:
    """One run's scenario: ``base`` with the grid values ``params``, on random world ``seed``, for
    ``duration``; a !LogDistance field's shadowing drawn from the world's seed if ``shadowing_per_world``; a
    !Plume's wind turned (its speed kept) to blow from the source towards the start if ``wind_towards_start``."""
    sc = random_world(apply(base, params), generator, seed)
    field = sc.source.field
    if shadowing_per_world and isinstance(field, LogDistance):
        sc.source = dataclasses.replace(sc.source, field=dataclasses.replace(field, seed=seed))
    if wind_towards_start and isinstance(field, Plume):
        d = [a - b for a, b in zip(sc.start, sc.source.position)]
        scale = math.hypot(*field.wind) / max(math.hypot(*d), 1e-12)
        sc.source = dataclasses.replace(sc.source, field=dataclasses.replace(field, wind=[scale * v for v in d]))
    return dataclasses.replace(sc, duration=duration, stop_when_reached=sc.stop_when_reached or stop_when_reached)


@dataclasses.dataclass
class Sweep:
    """A loaded spec: the base scenario and the list of runs (grid point index, params, seed)."""

    spec: SweepSpec
    base: Scenario
    source: str
    points: list[dict]

    @property
    def seeds(self) -> list[int]:
        """The world seeds, first_seed to first_seed + count - 1."""
        w = self.spec.worlds
        return list(range(w.first_seed, w.first_seed + w.count))

    def runs(self) -> list[tuple[int, dict, int]]:
        """Every (grid point index, params, seed), grid point by grid point."""
        return [(i, p, s) for i, p in enumerate(self.points) for s in self.seeds]

    def scenario(self, params: dict, seed: int) -> Scenario:
        """The scenario of one run: the base with ``params`` set, on world ``seed``."""
        w = self.spec.worlds
        return world_scenario(self.base, params, w.generator, seed, self.spec.duration, self.spec.stop_when_reached,
                              w.shadowing_per_world, w.wind_towards_start)

    @property
    def varied(self) -> list[str]:
        """The grid fields with more than one value."""
        return [k for k in GRID_FIELDS if len(getattr(self.spec.grid, k)) > 1]


SWEEP_DIR = Path(__file__).parent / "sweeps"


def bundled_sweeps() -> list[str]:
    """Names of the sweep specs shipped with the package."""
    return sorted(q.stem for q in SWEEP_DIR.glob("*.yaml"))


def _spec_path(path, source: str) -> Path:
    p = Path(path)
    if not p.exists() and (SWEEP_DIR / f"{source}.yaml").is_file():
        p = SWEEP_DIR / f"{source}.yaml"  # a bundled spec by name
    if not p.is_file():
        raise ScenarioError("no such file" if not p.exists() else "not a file", "", source)
    return p


def _check_spec(spec: SweepSpec, fail) -> None:
    if not (math.isfinite(spec.duration) and spec.duration > 0):
        fail("duration", f"must be positive, got {spec.duration:g}")
    if spec.worlds.count < 1:
        fail("worlds.count", f"must be at least 1, got {spec.worlds.count}")
    if spec.worlds.count > MAX_RUNS:
        fail("worlds.count", f"at most {MAX_RUNS:,} worlds, got {spec.worlds.count:,}")
    if not 0 <= spec.worlds.first_seed <= 2**32 - spec.worlds.count:
        fail("worlds.first_seed", f"seeds run from 0 to 2^32 - 1, got first_seed {spec.worlds.first_seed}")
    if spec.worlds.generator.obstacles > MAX_OBSTACLES:
        fail("worlds.generator.obstacles", f"at most {MAX_OBSTACLES}, got {spec.worlds.generator.obstacles}")
    if not 0 <= spec.workers <= max_workers():
        fail("workers", f"must be from 0 (one per core) to {max_workers()} ({WORKERS_PER_CORE} per core of this "
                        f"machine), got {spec.workers}")
    for field, problem in spec.worlds.generator.check():
        fail(f"worlds.generator.{field}", problem)
    g = spec.worlds.generator
    if g.obstacles * (g.radius_max + g.gap) ** 2 > 0.5 * g.workspace_radius**2:  # area the discs need
        fail("worlds.generator.obstacles", f"{g.obstacles} discs of radius up to {g.radius_max:g} m with gap "
             f"{g.gap:g} m do not fit in half the workspace's area; fewer or smaller ones")


def _grid_points(spec: SweepSpec, fail) -> list[dict]:
    sizes = [len(getattr(spec.grid, key)) or 1 for key in GRID_FIELDS]
    if math.prod(sizes) * spec.worlds.count > MAX_RUNS:
        fail("grid", f"{math.prod(sizes):,} grid points x {spec.worlds.count:,} worlds; at most {MAX_RUNS:,} runs")
    axes = []
    for key in GRID_FIELDS:
        values = getattr(spec.grid, key)
        if len(set(map(repr, values))) != len(values):
            fail(f"grid.{key}", "repeated value")
        axes.append([(key, v) for v in values])
    return [dict(combo) for combo in itertools.product(*[a for a in axes if a])]


MAX_CHECKED_POINTS = 500  # our choice: grid points validated at load (each takes a few ms)


def _culprit(sweep: Sweep, params: dict, err: ScenarioError) -> tuple[str, str]:
    """(field, problem) for a grid point that cannot run: the one grid value that fails alone with the base
    scenario, else the combination."""
    for key, value in params.items():
        try:
            validate(sweep.scenario({key: value}, sweep.seeds[0]))
        except ScenarioError as alone:
            return f"grid.{key}[{getattr(sweep.spec.grid, key).index(value)}]", alone.problem
        except ValueError:
            continue
    shown = ", ".join(f"{k} = {grid_value(params, sweep.base, k)}" for k in params)
    return "grid", f"the point ({shown}): {err.field}: {err.problem}"


def _check_grid_values(sweep: Sweep, fail) -> None:
    """The base scenario and every grid value must make a valid scenario (checked on the first world)."""
    for base, params in [(True, {})] + [(False, p) for p in sweep.points[:MAX_CHECKED_POINTS]]:
        try:  # every combination must run; name the value at fault
            validate(sweep.scenario(params, sweep.seeds[0]))
        except ScenarioError as err:
            if base:
                fail("base", f"on random world {sweep.seeds[0]}: {err.field}: {err.problem}" if err.field
                     else err.problem)
            else:
                fail(*_culprit(sweep, params, err))
        except ValueError as err:
            fail("worlds.generator", str(err))
    loops = sweep.spec.grid.loop or [sweep.base.esc.loop]
    if sweep.spec.grid.speed and not any(loop.normalized for loop in loops):
        fail("grid.speed", "a speed applies to a normalized loop (esc.loop: !Normalized) only")
    if sweep.spec.grid.lidar_noise and not isinstance(sweep.base.detection, Lidar):
        fail("grid.lidar_noise", "a lidar noise applies to a base scenario with detection: !Lidar only")
    fields = sweep.spec.grid.field or [sweep.base.source.field]
    for key in _FIELD_AXES:
        if getattr(sweep.spec.grid, key) and not all(isinstance(f, LogDistance) for f in fields):
            fail(f"grid.{key}", "applies to a !LogDistance source field only (the base's, or every grid.field)")


def load_sweep(path: typing.Union[str, Path]) -> Sweep:
    """Read and check a spec (a path, or a bundled name: ``bundled_sweeps()``).

    Args:
        path: a YAML file, or the name of a bundled spec.
    Returns:
        The Sweep: the spec, its base scenario and its grid points.
    Raises:
        ScenarioError: one line naming the file and the field.
    """
    source = str(path)
    p = _spec_path(path, source)
    spec = read_yaml(read_text(p, source), SweepSpec, source)

    def fail(field, problem):
        raise ScenarioError(problem, field, source)

    candidate = spec.base if spec.base in bundled_scenarios() else str(p.parent / spec.base)
    try:
        base = load_scenario(candidate)
    except ScenarioError as err:
        fail("base", str(err))
    _check_spec(spec, fail)
    sweep = Sweep(spec, base, source, _grid_points(spec, fail))
    _check_grid_values(sweep, fail)
    return sweep
