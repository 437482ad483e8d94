"""Sweeps: one scenario over seeded random worlds and a grid of parameters, run in parallel.

A spec (YAML, loaded into ``SweepSpec`` with pydrake's ``yaml_load_typed``) names a base scenario, the
random-world generator (``random_worlds``) and its seeds, and a grid: for each grid field a list of values
(empty: the base scenario's value). The runs are the Cartesian product of the grid times the seeds; each
is simulated in its own process (``simulate``, the fast path where it applies), on all local cores by
default, or on a Dask cluster given its scheduler address. One CSV row per run; a summary per grid point.

    grid field   scenario field
    alpha        esc.alpha          omega   esc.omega       C      esc.C         h   esc.h
    k            navigation.k       noise   source.noise_std
    loop         esc.loop (paper | normalized)              speed  esc.speed
"""



import csv
import dataclasses
import itertools
import json
import math
import os
import sys
import time
import typing
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from pathlib import Path

from pydrake.common.yaml import yaml_load_data, yaml_load_typed

from .errors import ScenarioError
from .output_folder import output_folder
from .random_worlds import RandomWorldConfig, random_world
from .scenario import Scenario, _check_node, _yaml_problem, bundled_scenarios, load_scenario, parse_scenario


@dataclasses.dataclass
class WorldsConfig:
    """Seeds ``first_seed`` .. ``first_seed + count - 1`` of the generator."""

    first_seed: int = 0
    count: int = 100
    generator: RandomWorldConfig = dataclasses.field(default_factory=RandomWorldConfig)


@dataclasses.dataclass
class GridConfig:
    alpha: list[float] = dataclasses.field(default_factory=list)
    omega: list[float] = dataclasses.field(default_factory=list)
    C: list[float] = dataclasses.field(default_factory=list)
    h: list[float] = dataclasses.field(default_factory=list)
    k: list[float] = dataclasses.field(default_factory=list)
    noise: list[float] = dataclasses.field(default_factory=list)
    loop: list[str] = dataclasses.field(default_factory=list)
    speed: list[float] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class SweepSpec:
    name: str = "sweep"
    base: str = "particle_static"  # a bundled scenario, or a YAML path relative to the spec
    duration: float = 200.0  # simulated seconds per run
    worlds: WorldsConfig = dataclasses.field(default_factory=WorldsConfig)
    grid: GridConfig = dataclasses.field(default_factory=GridConfig)
    workers: int = 0  # local processes; 0: one per core
    scheduler: str = ""  # a Dask scheduler address (tcp://host:port); empty: local processes


GRID_FIELDS = {
    "alpha": ("esc", "alpha"),
    "omega": ("esc", "omega"),
    "C": ("esc", "C"),
    "h": ("esc", "h"),
    "k": ("navigation", "k"),
    "noise": ("source", "noise_std"),
    "loop": ("esc", "loop"),
    "speed": ("esc", "speed"),
}
RESULT_FIELDS = (
    "reached", "time_to_reach_s", "final_error_m", "min_clearance_m", "collided", "status",
    "implementation", "wall_time_s",
)


def apply(base: Scenario, params: dict) -> Scenario:
    """``base`` with the grid values ``params`` ({grid field: value}) set."""
    sc = dataclasses.replace(base)
    for key, value in params.items():
        section, field = GRID_FIELDS[key]
        setattr(sc, section, dataclasses.replace(getattr(sc, section), **{field: value}))
    return sc


@dataclasses.dataclass
class Sweep:
    """A loaded spec: the base scenario and the list of runs (grid point index, params, seed)."""

    spec: SweepSpec
    base: Scenario
    source: str
    points: list[dict]

    @property
    def seeds(self) -> list[int]:
        w = self.spec.worlds
        return list(range(w.first_seed, w.first_seed + w.count))

    def runs(self) -> list[tuple[int, dict, int]]:
        return [(i, p, s) for i, p in enumerate(self.points) for s in self.seeds]

    def scenario(self, params: dict, seed: int) -> Scenario:
        sc = random_world(apply(self.base, params), self.spec.worlds.generator, seed)
        return dataclasses.replace(sc, duration=self.spec.duration)

    @property
    def varied(self) -> list[str]:
        """The grid fields with more than one value."""
        return [k for k in GRID_FIELDS if len(getattr(self.spec.grid, k)) > 1]


SWEEP_DIR = Path(__file__).parent / "sweeps"


def bundled_sweeps() -> list[str]:
    """Names of the sweep specs shipped with the package."""
    return sorted(q.stem for q in SWEEP_DIR.glob("*.yaml"))


def load_sweep(path: typing.Union[str, Path]) -> Sweep:
    """Read and check a spec (a path, or a bundled name: ``bundled_sweeps()``); every problem is a one-line ScenarioError naming the file and the field."""
    source = str(path)
    p = Path(path)
    if not p.exists() and (SWEEP_DIR / f"{source}.yaml").is_file():
        p = SWEEP_DIR / f"{source}.yaml"  # a bundled spec by name
    if not p.is_file():
        raise ScenarioError("no such file" if not p.exists() else "not a file", "", source)
    try:
        text = p.read_text()
    except (OSError, UnicodeDecodeError) as err:
        raise ScenarioError(f"cannot read: {err.strerror or err}", "", source) from None
    try:
        raw = yaml_load_data(data=text) if text.strip() else {}
    except Exception as err:
        raise ScenarioError(_yaml_problem(err), "", source) from None
    _check_node(raw or {}, SweepSpec, "", source)
    try:
        spec = yaml_load_typed(schema=SweepSpec, data=text) if text.strip() else SweepSpec()
    except Exception as err:  # the walk above should have caught it; keep the one-line promise anyway
        raise ScenarioError(str(err).splitlines()[0], "", source) from None

    def fail(field, problem):
        raise ScenarioError(problem, field, source)

    candidate = spec.base if spec.base in bundled_scenarios() else str(p.parent / spec.base)
    try:
        base = load_scenario(candidate)
    except ScenarioError as err:
        fail("base", str(err))
    if not (math.isfinite(spec.duration) and spec.duration > 0):
        fail("duration", f"must be positive, got {spec.duration:g}")
    if spec.worlds.count < 1:
        fail("worlds.count", f"must be at least 1, got {spec.worlds.count}")
    if spec.workers < 0:
        fail("workers", f"must be >= 0 (0: one per core), got {spec.workers}")
    for field, problem in spec.worlds.generator.check():
        fail(f"worlds.generator.{field}", problem)
    axes = []
    for key in GRID_FIELDS:
        values = getattr(spec.grid, key)
        if len(set(map(str, values))) != len(values):
            fail(f"grid.{key}", "repeated value")
        axes.append([(key, v) for v in values])
    points = [dict(combo) for combo in itertools.product(*[a for a in axes if a])]
    sweep = Sweep(spec, base, source, points)
    # every grid value must make a valid scenario (checked on the first world)
    for key in GRID_FIELDS:
        for j, value in enumerate(getattr(spec.grid, key)):
            try:
                sweep.scenario({key: value}, sweep.seeds[0]).validate()
            except ScenarioError as err:
                fail(f"grid.{key}[{j}]", err.problem)
            except ValueError as err:
                fail("worlds.generator", str(err))
    return sweep


def run_one(base_yaml: str, generator: dict, params: dict, seed: int, duration: float) -> dict:
    """Simulate one world (in a worker process): the CSV row's results."""
    from .simulation import simulate

    base = parse_scenario(base_yaml)
    sc = random_world(apply(base, params), RandomWorldConfig(**generator), seed)
    sc = dataclasses.replace(sc, duration=duration)
    t0 = time.perf_counter()
    try:
        s = simulate(sc).summary
    except Exception as err:  # one failed world is a row, not the end of the sweep
        return {"reached": False, "time_to_reach_s": None, "final_error_m": None, "min_clearance_m": None,
                "collided": False, "status": "error: " + (str(err).splitlines() or [type(err).__name__])[0][:200],
                "implementation": "", "wall_time_s": round(time.perf_counter() - t0, 3)}
    return {
        "reached": s["reached"],
        "time_to_reach_s": s["time_to_reach_s"],
        "final_error_m": s["final_error_m"],
        "min_clearance_m": s["min_clearance_m"],
        "collided": s["collided"],
        "status": s["status"],
        "implementation": s["run"]["implementation"],
        "wall_time_s": round(time.perf_counter() - t0, 3),
    }


class _Bar:
    """A one-line progress bar on stderr (redrawn on a terminal, every 10 % otherwise)."""

    def __init__(self, total: int, where: str, enabled: bool = True):
        self.total, self.where, self.enabled = total, where, enabled
        self.tty = sys.stderr.isatty()
        self.t0 = time.perf_counter()
        self.shown = -1

    def __call__(self, done: int) -> None:
        if not self.enabled:
            return
        tenth = 10 * done // self.total
        if not self.tty and tenth == self.shown:
            return
        self.shown = tenth
        n = 30 * done // self.total
        line = f"[{'#' * n}{' ' * (30 - n)}] {done}/{self.total} runs on {self.where}, {time.perf_counter() - self.t0:.0f} s"
        sys.stderr.write(("\r" + line) if self.tty else (line + "\n"))
        if self.tty and done == self.total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def execute(sweep: Sweep, scheduler: str = "", workers: int = 0, progress: bool = True,
            connect_timeout: str = "20s") -> list[dict]:
    """Run every (grid point, seed); rows in grid-point then seed order. With a Dask ``scheduler`` address
    the runs go to its workers (which need navesc-drake installed, as ``run_one`` is sent by reference)."""
    runs = sweep.runs()
    base_yaml = sweep.base.to_yaml()
    generator = dataclasses.asdict(sweep.spec.worlds.generator)
    args = [(base_yaml, generator, params, seed, sweep.spec.duration) for _, params, seed in runs]
    results: list = [None] * len(runs)
    scheduler = scheduler or sweep.spec.scheduler
    if scheduler:
        try:
            from dask.distributed import Client, as_completed as dask_completed
        except ImportError:
            raise ScenarioError("needs Dask: python -m pip install '.[dask]'", "--scheduler", sweep.source) from None
        try:
            client = Client(scheduler, timeout=connect_timeout)
        except (OSError, TimeoutError, ValueError) as err:
            problem = str(err).splitlines()[0] if str(err) else type(err).__name__
            raise ScenarioError(f"cannot connect to {scheduler}: {problem}", "--scheduler", sweep.source) from None
        with client:
            n = len(client.scheduler_info().get("workers", {}))
            bar = _Bar(len(runs), f"Dask {scheduler} ({n} workers)", progress)
            futures = [client.submit(run_one, *a, pure=False) for a in args]
            index = {f.key: i for i, f in enumerate(futures)}
            for done, future in enumerate(dask_completed(futures), 1):
                results[index[future.key]] = future.result()
                bar(done)
    else:
        n = workers or sweep.spec.workers or os.cpu_count() or 1
        bar = _Bar(len(runs), f"{n} local processes", progress)
        with ProcessPoolExecutor(max_workers=n, mp_context=get_context("spawn")) as pool:
            futures = {pool.submit(run_one, *a): i for i, a in enumerate(args)}
            for done, future in enumerate(as_completed(futures), 1):
                results[futures[future]] = future.result()
                bar(done)
    rows = []
    for (point, params, seed), res in zip(runs, results):
        row = {"point": point, "seed": seed}
        for key in GRID_FIELDS:
            row[key] = params.get(key, _base_value(sweep.base, key))
        row.update(res)
        rows.append(row)
    return rows


def _base_value(base: Scenario, key: str):
    section, field = GRID_FIELDS[key]
    return getattr(getattr(base, section), field)


def summarize_rows(sweep: Sweep, rows: list[dict]) -> list[dict]:
    """Per grid point: runs, reached, success rate, collisions, time-to-reach and clearance statistics."""
    out = []
    for i, params in enumerate(sweep.points or [{}]):
        mine = [r for r in rows if r["point"] == i]
        times = sorted(r["time_to_reach_s"] for r in mine if r["reached"] and r["time_to_reach_s"] is not None)
        clear = [r["min_clearance_m"] for r in mine if r["min_clearance_m"] is not None]
        out.append({
            "point": i,
            "params": {k: params.get(k, _base_value(sweep.base, k)) for k in GRID_FIELDS},
            "runs": len(mine),
            "reached": sum(r["reached"] for r in mine),
            "success_rate": sum(r["reached"] for r in mine) / len(mine),
            "collisions": sum(r["collided"] for r in mine),
            "median_time_to_reach_s": times[len(times) // 2] if times else None,
            "max_time_to_reach_s": times[-1] if times else None,
            "min_clearance_m": min(clear) if clear else float("nan"),
            "errors": sum(str(r["status"]).startswith("error") for r in mine),
            "wall_time_s": round(sum(r["wall_time_s"] for r in mine), 2),
        })
    return out


def label(sweep: Sweep, params: dict) -> str:
    """A grid point's name from the fields that vary ("base" when none does)."""
    keys = sweep.varied or [k for k in GRID_FIELDS if getattr(sweep.spec.grid, k)]
    return ", ".join(f"{k} = {params[k]}" for k in keys) or "base"


def write(sweep: Sweep, rows: list[dict], summary: list[dict], out: Path, wall_time: float) -> None:
    """results.csv, summary.json, success_rate.png and clearance_histogram.png, all or nothing."""
    import matplotlib

    matplotlib.use("Agg")
    from .plotting import plot_sweep

    with output_folder(out) as tmp:
        columns = ["point", "seed", *GRID_FIELDS, *RESULT_FIELDS]
        with open(tmp / "results.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=columns)
            w.writeheader()
            for r in rows:
                w.writerow({k: ("" if r[k] is None else r[k]) for k in columns})
        doc = {
            "name": sweep.spec.name,
            "base": sweep.base.name,
            "spec": sweep.source,
            "duration_s": sweep.spec.duration,
            "worlds": dataclasses.asdict(sweep.spec.worlds),
            "wall_time_s": round(wall_time, 2),
            "points": [{**s, "label": label(sweep, s["params"])} for s in summary],
        }
        (tmp / "summary.json").write_text(json.dumps(doc, indent=2) + "\n")
        plot_sweep(doc, rows, tmp / "success_rate.png", tmp / "clearance_histogram.png")
