"""Running a sweep: each (grid point, seed) simulated in its own process (``simulate``, the fast path where
it applies), on all local cores by default, or on a Dask cluster given its scheduler address; one CSV row
per run, a summary per grid point, and two plots. A run with an online map also reports its final map
against the true obstacles (``analysis.map_accuracy``): entries, obstacles matched, duplicates (an entry
matched to an obstacle already matched), phantoms (an entry matched to none)."""

from __future__ import annotations

import csv
import dataclasses
import json
import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import active_children, get_context
from pathlib import Path

from ..config.loading import parse_scenario
from ..config.random_worlds import RandomWorldConfig
from ..config.sweep_spec import GRID_FIELDS, Sweep, grid_value, world_scenario
from ..errors import ScenarioError
from .output_folder import output_folder
from .progress import Progress
from .text import first_line

__all__ = ["MAP_FIELDS", "RESULT_FIELDS", "execute", "label", "run_one", "summarize_rows", "write"]

# a run's fields copied from its summary.json
SUMMARY_FIELDS = ("reached", "time_to_reach_s", "final_error_m", "min_clearance_m", "collided", "status")
RESULT_FIELDS = (
    *SUMMARY_FIELDS, "implementation", "wall_time_s", "simulated_s",
    "unknown_obstacles", "map_entries", "obstacles_matched", "duplicates", "phantoms",
)
MAP_FIELDS = {"unknown_obstacles": "obstacles", "map_entries": "entries", "obstacles_matched": "matched",
              "duplicates": "duplicates", "phantoms": "phantoms"}  # row field -> ``map_accuracy`` key


def run_one(base_yaml: str, generator: dict, params: dict, seed: int, duration: float,
            stop_when_reached: bool = False, shadowing_per_world: bool = True, wind_towards_start: bool = False) -> dict:
    """Simulate one world (in a worker process): the CSV row's results."""
    from ..analysis.map_accuracy import map_accuracy
    from ..sim.simulation import simulate

    t0 = time.perf_counter()
    try:
        base = parse_scenario(base_yaml)
        sc = world_scenario(base, params, RandomWorldConfig(**generator), seed, duration, stop_when_reached,
                            shadowing_per_world, wind_towards_start)
        result = simulate(sc)
        s = result.summary
    except Exception as err:  # one failed world is a row, not the end of the sweep
        return {**dict.fromkeys(RESULT_FIELDS), "reached": False, "collided": False,
                "status": "error: " + first_line(err), "implementation": "",
                "wall_time_s": round(time.perf_counter() - t0, 3)}
    accuracy = {}
    if result.map_state is not None:  # an online map: its entries against the true obstacles
        accuracy = map_accuracy(sc.make_world(), result.final_map, len(sc.make_obstacle_map().obstacles),
                                sc.navigation.inflation)
    return {
        **{field: s[field] for field in SUMMARY_FIELDS},
        "implementation": s["run"]["implementation"],
        "wall_time_s": round(time.perf_counter() - t0, 3),
        "simulated_s": float(s["run"]["duration_s"] if s["stopped_when_reached_s"] is None else s["stopped_when_reached_s"]),
        **{field: accuracy.get(key) for field, key in MAP_FIELDS.items()},
    }


def _run_on_dask(sweep: Sweep, args: list, scheduler: str, progress: bool, connect_timeout: str) -> list:
    try:
        from dask.distributed import Client, as_completed as dask_completed
    except ImportError:
        raise ScenarioError("needs Dask: python -m pip install '.[dask]'", "--scheduler", sweep.source) from None
    try:
        client = Client(scheduler, timeout=connect_timeout)
    except (OSError, TimeoutError, ValueError) as err:
        problem = str(err).splitlines()[0] if str(err) else type(err).__name__
        raise ScenarioError(f"cannot connect to {scheduler}: {problem}", "--scheduler", sweep.source) from None
    results: list = [None] * len(args)
    with client:
        n = len(client.scheduler_info().get("workers", {}))
        bar = Progress(len(args), "runs", f"sweep on Dask {scheduler} ({n} workers)", progress)
        futures = [client.submit(run_one, *a, pure=False) for a in args]
        index = {f.key: i for i, f in enumerate(futures)}
        for done, future in enumerate(dask_completed(futures), 1):
            results[index[future.key]] = future.result()
            bar.update_to(done)
        bar.close()
    return results


def _run_locally(args: list, workers: int, progress: bool) -> list:
    """Every run in a pool of local processes; stopped (Ctrl-C, SIGTERM), the queued runs are dropped and
    the workers ended, rather than waited for."""
    results: list = [None] * len(args)
    bar = Progress(len(args), "runs", f"sweep on {workers} local processes", progress)
    before = set(active_children())
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn"))
    try:
        futures = {pool.submit(run_one, *a): i for i, a in enumerate(args)}
        for done, future in enumerate(as_completed(futures), 1):
            results[futures[future]] = future.result()
            bar.update_to(done)
    except BaseException:
        pool.shutdown(wait=False, cancel_futures=True)
        for worker in set(active_children()) - before:
            worker.terminate()
        raise
    pool.shutdown()
    bar.close()
    return results


def execute(sweep: Sweep, scheduler: str = "", workers: int = 0, progress: bool = True,
            connect_timeout: str = "20s") -> list[dict]:
    """Run every (grid point, seed).

    Args:
        sweep: a loaded Sweep.
        scheduler: a Dask scheduler address (default: the spec's; empty: local processes). Its workers need
            navesc-drake installed, as ``run_one`` is sent by reference.
        workers: local processes (0: the spec's, or one per core).
        progress: show a progress bar on stderr.
    Returns:
        One row (a dict) per run, in grid-point then seed order.
    """
    runs = sweep.runs()
    base_yaml = sweep.base.to_yaml()
    generator = dataclasses.asdict(sweep.spec.worlds.generator)
    args = [(base_yaml, generator, params, seed, sweep.spec.duration, sweep.spec.stop_when_reached,
             sweep.spec.worlds.shadowing_per_world, sweep.spec.worlds.wind_towards_start) for _, params, seed in runs]
    scheduler = scheduler or sweep.spec.scheduler
    if scheduler:
        results = _run_on_dask(sweep, args, scheduler, progress, connect_timeout)
    else:
        results = _run_locally(args, workers or sweep.spec.workers or os.cpu_count() or 1, progress)
    return [{"point": point, "seed": seed, **{key: grid_value(params, sweep.base, key) for key in GRID_FIELDS}, **res}
            for (point, params, seed), res in zip(runs, results)]


def _map_totals(rows: list[dict]) -> dict:
    """The map fields summed over ``rows`` (None where no row has an online map)."""
    out = {}
    for field in MAP_FIELDS:
        values = [r.get(field) for r in rows if r.get(field) is not None]
        out[field] = sum(values) if values else None
    return out


def summarize_rows(sweep: Sweep, rows: list[dict]) -> list[dict]:
    """Per grid point: runs, reached, success rate, collisions, time-to-reach and clearance statistics, and
    for online maps the totals of ``MAP_FIELDS`` (entries, true obstacles matched, duplicates, phantoms:
    ``analysis.map_accuracy``)."""
    out = []
    for i, params in enumerate(sweep.points or [{}]):
        mine = [r for r in rows if r["point"] == i]
        times = sorted(r["time_to_reach_s"] for r in mine if r["reached"] and r["time_to_reach_s"] is not None)
        clear = [r["min_clearance_m"] for r in mine if r["min_clearance_m"] is not None]
        out.append({
            "point": i,
            "params": {k: grid_value(params, sweep.base, k) for k in GRID_FIELDS},
            "runs": len(mine),
            "reached": sum(r["reached"] for r in mine),
            "success_rate": sum(r["reached"] for r in mine) / len(mine),
            "collisions": sum(r["collided"] for r in mine),
            "median_time_to_reach_s": times[len(times) // 2] if times else None,
            "max_time_to_reach_s": times[-1] if times else None,
            "min_clearance_m": min(clear) if clear else None,
            "errors": sum(str(r["status"]).startswith("error") for r in mine),
            "wall_time_s": round(sum(r["wall_time_s"] for r in mine), 2),
            "simulated_s": round(sum(r.get("simulated_s") or 0.0 for r in mine), 2),
            **_map_totals(mine),
        })
    return out


def label(sweep: Sweep, params: dict) -> str:
    """A grid point's name from the fields that vary ("base" when none does); ``params`` as plain data."""
    keys = sweep.varied or [k for k in GRID_FIELDS if getattr(sweep.spec.grid, k)]
    return ", ".join(f"{k} = {params[k]}" for k in keys) or "base"


def write(sweep: Sweep, rows: list[dict], summary: list[dict], out: Path, wall_time: float) -> None:
    """results.csv, summary.json, success_rate.png and clearance_histogram.png (and success_curve.png for a
    numeric grid axis: ``plotting.plot_sweep_curve``), all or nothing."""
    import matplotlib

    matplotlib.use("Agg")
    from .plotting import numeric_axis, plot_sweep, plot_sweep_curve

    with output_folder(out, "sweep") as tmp:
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
        if numeric_axis(doc["points"]) is not None:  # a numeric grid axis: the rate against it
            plot_sweep_curve(doc, rows, tmp / "success_curve.png")
