"""The random-world generator and ``navesc sweep``: local processes, a Dask LocalCluster, bad specs."""

import csv
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from navesc_drake.config.esc import Normalized, Paper
from navesc_drake.config.random_worlds import RandomWorldConfig, random_world
from navesc_drake.config.loading import load_scenario
from navesc_drake.sim.simulation import simulate
from navesc_drake.app.sweep import execute
from navesc_drake.config.sweep_spec import load_sweep

pytestmark = pytest.mark.slow  # the whole module: a run of the full suite, not the fast tier

NORMALIZED = "normalized(speed=0.1, speed_filter=4)"  # a loop's label: its name and fields
SPEC = """
name: tiny
base: particle_static
duration: 40.0
worlds: {first_seed: 3, count: 2}
grid:
  loop: [!Paper {}, !Normalized {}]
workers: 2
"""


def test_every_grid_field_has_an_axis_and_every_axis_a_field():
    """The YAML schema (GridConfig) and the table that reads and sets each axis (GRID_FIELDS) name the same
    fields in the same order: a field without an axis would be read and ignored."""
    import dataclasses

    from navesc_drake.config.sweep_spec import GRID_FIELDS, GridConfig

    assert [f.name for f in dataclasses.fields(GridConfig)] == list(GRID_FIELDS)


def test_generator_is_seeded_and_meets_its_constraints():
    cfg = RandomWorldConfig()
    base = load_scenario("particle_static")
    assert random_world(base, cfg, 7) == random_world(base, cfg, 7)
    assert random_world(base, cfg, 7).world != random_world(base, cfg, 8).world
    for seed in range(200):
        sc = random_world(base, cfg, seed)
        sc.validate()
        obs = sc.world.obstacles
        src, start = np.array(sc.source.position), np.array(sc.start)
        assert len(obs) == cfg.obstacles
        assert np.all(np.abs(src) <= cfg.source_half_width)
        assert math.isclose(np.linalg.norm(start), cfg.start_radius)
        for i, o in enumerate(obs):
            c = np.array(o.center)
            assert cfg.radius_min <= o.radius <= cfg.radius_max
            assert np.linalg.norm(c) + o.radius <= cfg.workspace_radius - cfg.gap + 1e-12
            assert np.linalg.norm(c - src) >= o.radius + cfg.point_clearance
            assert np.linalg.norm(c - start) >= o.radius + cfg.point_clearance
            for o2 in obs[:i]:
                assert np.linalg.norm(c - np.array(o2.center)) >= o.radius + o2.radius + cfg.gap


def test_bundled_spec_compares_the_two_loops_on_100_worlds():
    sweep = load_sweep("random_worlds")
    assert sweep.spec.worlds.count == 100 and sweep.spec.duration == 200.0
    assert [p["loop"].name for p in sweep.points] == ["paper", "normalized"]
    assert sweep.spec.worlds.generator == RandomWorldConfig()
    assert len(sweep.runs()) == 200


def _cli(*args, cwd):
    return subprocess.run([sys.executable, "-m", "navesc_drake", *args], cwd=cwd, capture_output=True, text=True)


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep")
    (d / "tiny.yaml").write_text(SPEC)
    proc = _cli("sweep", "tiny.yaml", "--out", "out", cwd=d)
    assert proc.returncode == 0, proc.stderr
    return d, proc


def test_sweep_writes_rows_summary_and_plots(local_sweep):
    d, proc = local_sweep
    rows = list(csv.DictReader(open(d / "out" / "results.csv")))
    assert [(r["loop"], r["seed"]) for r in rows] == [("paper", "3"), ("paper", "4"), (NORMALIZED, "3"), (NORMALIZED, "4")]
    assert {"seed", "alpha", "omega", "C", "h", "k", "noise", "reached", "time_to_reach_s", "min_clearance_m",
            "collided"} <= set(rows[0])
    doc = json.loads((d / "out" / "summary.json").read_text())
    assert [p["runs"] for p in doc["points"]] == [2, 2]
    assert [p["label"] for p in doc["points"]] == ["loop = paper", f"loop = {NORMALIZED}"]
    for name in ("success_rate.png", "clearance_histogram.png"):
        assert (d / "out" / name).stat().st_size > 10_000
    assert not (d / "out" / "success_curve.png").exists()  # its one varied axis is a loop, not a number
    assert f"loop = {NORMALIZED}" in proc.stdout


def test_a_numeric_axis_gets_the_rate_against_it_and_where_the_failures_ended(tmp_path):
    """plot_sweep_curve: one line per value of the other varied parameter, a point per value of the numeric
    one at its rate; the failures' final distances beside it."""
    import matplotlib

    matplotlib.use("Agg")
    from navesc_drake.app.plotting import numeric_axis, plot_sweep_curve

    points, rows = [], []
    for i, (db, ell) in enumerate([(0.0, 0.5), (4.0, 0.5), (0.0, 1.0), (4.0, 1.0)]):
        points.append({"point": i, "params": {"field": "LogDistance(d0=0.1)", "shadowing_db": db, "correlation_m": ell,
                                              "margin": 3.0}, "runs": 2, "success_rate": 1.0 - db / 8.0,
                       "collisions": int(db == 4.0 and ell == 1.0)})
        rows += [{"point": i, "reached": True, "final_error_m": 0.01},
                 {"point": i, "reached": db == 0.0, "final_error_m": 0.5 + db / 10.0}]
    assert numeric_axis(points) == "shadowing_db" and numeric_axis(points[:1]) is None
    fig = plot_sweep_curve({"name": "test", "points": points}, rows, tmp_path / "curve.png")
    rate, ends = fig.axes
    lines = [line for line in rate.get_lines() if line.get_marker() == "o"]
    assert len(lines) == 2 and all(list(line.get_ydata()) == [100.0, 50.0] for line in lines)
    assert sorted(np.round(np.concatenate([line.get_ydata() for line in ends.get_lines()]), 6)) == [0.9, 0.9]
    assert (tmp_path / "curve.png").stat().st_size > 10_000


def test_sweep_row_is_the_run_of_that_world(local_sweep):
    """A row holds what simulating that world directly gives (the sweep adds nothing of its own)."""
    d, _ = local_sweep
    row = list(csv.DictReader(open(d / "out" / "results.csv")))[3]
    base = load_scenario("particle_static")
    base.esc.loop = Normalized()
    sc = random_world(base, RandomWorldConfig(), 4)
    s = simulate(sc, duration=40.0).summary
    assert float(row["min_clearance_m"]) == pytest.approx(s["min_clearance_m"], abs=1e-12)
    assert float(row["final_error_m"]) == pytest.approx(s["final_error_m"], abs=1e-12)
    assert row["reached"] == str(s["reached"])


def test_sweep_on_a_dask_cluster_gives_the_same_rows(local_sweep, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    d, _ = local_sweep
    sweep = load_sweep(d / "tiny.yaml")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        rows = execute(sweep, scheduler=cluster.scheduler_address, progress=False)
    local = list(csv.DictReader(open(d / "out" / "results.csv")))
    assert len(rows) == len(local)
    for r, l in zip(rows, local):
        assert (r["loop"], str(r["seed"])) == (l["loop"], l["seed"])
        assert r["final_error_m"] == pytest.approx(float(l["final_error_m"]), abs=1e-12)
        assert r["min_clearance_m"] == pytest.approx(float(l["min_clearance_m"]), abs=1e-12)


@pytest.mark.parametrize(
    "text, field",
    [
        ("worlds: {count: 0}", "worlds.count"),
        ("grid: {loop: [!Paper {}, !Fast {}]}", "grid.loop[1]"),
        ("grid: {loop: [paper]}", "grid.loop[0]"),
        ("grid: {speed: [0.1, 0.2]}", "grid.speed"),
        ("grid: {alpha: [0.07, -1.0]}", "grid.alpha[1]"),
        ("grid: {omega: [40, 40]}", "grid.omega"),
        ("grid: {gains: [1]}", "grid.gains"),
        ("worlds: {generator: {radius_max: 0.1}}", "worlds.generator.radius_max"),
        ("base: nowhere.yaml", "base"),
        ("duration: -5", "duration"),
        ("grid: {alpha: fast}", "grid.alpha"),
        ("workers: 100000", "workers"),
    ],
)
def test_bad_spec_is_one_line_exit_2_nothing_written(tmp_path, text, field):
    (tmp_path / "bad.yaml").write_text(text + "\n")
    proc = _cli("sweep", "bad.yaml", "--out", "out", cwd=tmp_path)
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"navesc: error: bad.yaml: {field}:"), proc.stderr
    assert not (tmp_path / "out").exists()


def test_unreachable_scheduler_is_one_line(tmp_path):
    from navesc_drake.errors import ScenarioError

    (tmp_path / "tiny.yaml").write_text(SPEC)
    sweep = load_sweep(tmp_path / "tiny.yaml")
    with pytest.raises(ScenarioError, match="--scheduler: cannot connect to tcp://127.0.0.1:9"):
        execute(sweep, scheduler="tcp://127.0.0.1:9", progress=False, connect_timeout="1s")


def test_a_failing_run_is_a_row_not_a_crash(monkeypatch, tmp_path):
    """A world whose simulation raises is recorded with status "error: ..." and the sweep goes on."""
    import navesc_drake.sim.simulation as simulation
    from navesc_drake.app.sweep import run_one, summarize_rows

    def broken(scenario, *a, **k):
        raise RuntimeError("integrator gave up\nmore detail")

    monkeypatch.setattr(simulation, "simulate", broken)
    (tmp_path / "tiny.yaml").write_text(SPEC)
    sweep = load_sweep(tmp_path / "tiny.yaml")
    row = run_one(sweep.base.to_yaml(), {}, {"loop": Paper()}, 3, 5.0)
    assert row["status"] == "error: integrator gave up" and row["reached"] is False
    rows = [{"point": 0, "seed": 3, **row}, {"point": 1, "seed": 3, **row}]
    summary = summarize_rows(sweep, rows)
    assert summary[0]["errors"] == 1 and summary[0]["reached"] == 0


def test_unknown_worlds_are_discovered_by_the_base_detection_model():
    """With ``unknown: true`` every generated obstacle is unknown to the agent; the bundled unknown-world
    specs pair it with the base's proximity detection, k from 0 (adaptive) or k = 6 fixed."""
    adaptive, fixed = load_sweep("unknown_worlds"), load_sweep("unknown_worlds_fixed_k")
    for sweep in (adaptive, fixed):
        sc = sweep.scenario(sweep.points[0], 7)
        assert sc.has_online_map and not any(o.known for o in sc.world.obstacles)
        assert sc.esc.is_normalized and sc.esc.C == -10.0 and sc.stop_when_reached
    assert adaptive.scenario(adaptive.points[0], 7).navigation.k == 0.0
    fixed_sc = fixed.scenario(fixed.points[0], 7)
    assert fixed_sc.navigation.k == 6.0 and fixed_sc.navigation.k_policy.name == "fixed"
    # the same worlds as the known-world generator draws, only unknown
    known = random_world(load_scenario("particle_static"), RandomWorldConfig(), 7)
    assert [o.center for o in known.world.obstacles] == [o.center for o in fixed_sc.world.obstacles]


def test_a_grid_point_is_checked_as_a_whole(tmp_path):
    """k = 6 with the fixed policy is valid together, though the fixed policy alone is not with a base at k = 0."""
    from navesc_drake.errors import ScenarioError

    (tmp_path / "ok.yaml").write_text("base: particle_unknown_adaptive\nworlds: {count: 1, generator: {unknown: true}}\n"
                                      "grid: {k: [6.0], k_policy: [!Fixed {}]}\n")
    assert load_sweep(tmp_path / "ok.yaml").points[0]["k"] == 6.0
    (tmp_path / "bad.yaml").write_text("base: particle_unknown_adaptive\nworlds: {count: 1, generator: {unknown: true}}\n"
                                       "grid: {k_policy: [!Fixed {}]}\n")
    with pytest.raises(ScenarioError, match="grid.k_policy"):
        load_sweep(tmp_path / "bad.yaml")


def test_workers_beyond_four_a_core_are_refused(tmp_path):
    import os

    (tmp_path / "tiny.yaml").write_text(SPEC)
    proc = _cli("sweep", "tiny.yaml", "--out", "out", "--workers", str(4 * (os.cpu_count() or 1) + 1), cwd=tmp_path)
    assert proc.returncode == 2 and "--workers: must be from 0 (one per core) to" in proc.stderr
    assert not (tmp_path / "out").exists()


def test_fields_and_shadowing_are_grid_axes_with_a_shadowing_per_world(tmp_path):
    spec = tmp_path / "fields.yaml"
    spec.write_text("base: particle_beacon_shadowed\nworlds: {count: 3}\n"
                    "grid:\n  shadowing_db: [0.0, 4.0]\n  correlation_m: [0.5]\n  margin: [3.0]\n")
    sweep = load_sweep(str(spec))
    assert len(sweep.runs()) == 6 and sweep.varied == ["shadowing_db"]
    (point, params, seed) = sweep.runs()[4]
    sc = sweep.scenario(params, seed)
    f = sc.source.field
    assert (f.shadowing_db, f.correlation_m, f.margin, f.seed) == (4.0, 0.5, 3.0, seed)  # the world's own draw
    assert sc.make_source_field().measurement.p0_est == f.p0_dbm + 12.0  # margin 3 x 4 dB
    spec.write_text("base: particle_beacon_shadowed\nworlds: {count: 2, shadowing_per_world: false}\n"
                    "grid:\n  shadowing_db: [2.0]\n")
    fixed = load_sweep(str(spec))
    assert {fixed.scenario(p, s).source.field.seed for _, p, s in fixed.runs()} == {0}
    spec.write_text("base: particle_static\nworlds: {count: 2}\n"
                    "grid:\n  field: [!Quadratic {}, !Plume {wind: [0.0, 1.0]}, !LogDistance {d0: 0.1}]\n")
    fields = load_sweep(str(spec))
    kinds = [type(fields.scenario(p, s).source.field).__name__ for _, p, s in fields.runs()]
    assert kinds == ["Quadratic"] * 2 + ["Plume"] * 2 + ["LogDistance"] * 2


@pytest.mark.parametrize("grid, field", [
    ("shadowing_db: [2.0]", "grid.shadowing_db: applies to a !LogDistance source field only"),
    ("field: [!Quadratic {}, !LogDistance {}]\n  margin: [1.0]", "grid.margin: applies to a !LogDistance"),
    ("field: [!Plume {wind: [1.0, 0.0, 0.0]}]", "grid.field[0]: expected 2 numbers"),
])
def test_field_axes_on_the_wrong_field_are_one_line(tmp_path, grid, field):
    from navesc_drake import ScenarioError

    spec = tmp_path / "bad.yaml"
    spec.write_text(f"base: particle_static\nworlds: {{count: 2}}\ngrid:\n  {grid}\n")
    with pytest.raises(ScenarioError, match=field.replace("[", r"\[").replace("]", r"\]").replace("!", "!")):
        load_sweep(str(spec))


def test_sensor_settings_are_grid_axes_that_build_the_chain(tmp_path):
    from navesc_drake.config.sensors import Dropout, Latency, Quantized, SampleHold
    from navesc_drake.config.sweep_spec import grid_value

    spec = tmp_path / "sensors.yaml"
    spec.write_text("base: particle_beacon\nworlds: {count: 1}\ngrid:\n  quantization: [0.0, 1.0]\n"
                    "  dropout: [0.1]\n  latency: [0.02]\n  sample_period: [0.01]\n")
    sweep = load_sweep(str(spec))
    chains = [sweep.scenario(p, s).source.sensor for _, p, s in sweep.runs()]
    assert chains[0] == [SampleHold(0.01), Dropout(0.1), Latency(0.02)]  # step 0: no quantiser
    assert chains[1] == [SampleHold(0.01), Quantized(1.0), Dropout(0.1), Latency(0.02)]
    assert [grid_value(p, sweep.base, "quantization") for p in sweep.points] == [0.0, 1.0]
    spec.write_text("base: particle_beacon\nworlds: {count: 1}\ngrid:\n  latency: [0.015]\n")
    from navesc_drake import ScenarioError

    with pytest.raises(ScenarioError, match=r"grid.latency\[0\]: .*whole number"):
        load_sweep(str(spec))


def test_a_plume_wind_can_be_turned_to_blow_towards_each_start():
    sweep = load_sweep("field_worlds")
    plume = [p for p in sweep.points if type(p["field"]).__name__ == "Plume"][0]
    for seed in sweep.seeds[:5]:
        sc = sweep.scenario(plume, seed)
        wind, d = np.array(sc.source.field.wind), np.array(sc.start) - np.array(sc.source.position)
        assert np.linalg.norm(wind) == pytest.approx(1.0, rel=1e-12)  # the spec's speed kept
        assert wind @ d == pytest.approx(np.linalg.norm(d), rel=1e-12)  # along source -> start
    quadratic = [p for p in sweep.points if type(p["field"]).__name__ == "Quadratic"][0]
    assert not hasattr(sweep.scenario(quadratic, 3).source.field, "wind")  # the other fields untouched
    fixed = load_sweep("plume_worlds")
    assert fixed.scenario(fixed.points[0], 3).source.field.wind == [0.0, 1.0]
