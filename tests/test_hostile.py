"""Hostile input, one case of each kind a hostile tester found: a closed stdout, a run killed while it
stages, names in other scripts, valid worlds whose post-processing or validation took minutes, a run
predicted to take long, values shown as written, Python tags, a very long name, output paths that cannot
be written, a moving source whose path crosses an obstacle, shapes that overlap between outline samples or
touch, and a sweep whose worlds the base scenario never discovers. Each asserts the exact behaviour: exit
status 2 with one line naming the file and the field (or the flag and the path), no traceback, nothing
written and nothing of the user's removed."""

import json
import math
import os
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

from navesc_drake.app.cli import main

TERMINATED = 128 + signal.SIGTERM  # the shell's status for SIGTERM, as navesc returns it
PYTHON = [sys.executable, "-m", "navesc_drake"]


def run_cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def one_error_line(err: str) -> str:
    """The single line of stderr, which must be an error and no traceback."""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith("navesc: error: "), err
    return lines[0]


class _Timeout(Exception):
    pass


def _within(seconds: int, call):
    """``call()``, failing the test if it takes more than ``seconds``."""
    def alarm(signum, frame):
        raise _Timeout()

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(seconds)
    try:
        return call()
    except _Timeout:
        pytest.fail(f"took more than {seconds} s")
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def _hidden(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


# 1. a closed standard output ------------------------------------------------------------------------------

@pytest.mark.parametrize("command", ["list", "run particle_collision --quiet --duration 0.1 --out o"])
def test_a_closed_stdout_is_one_line_before_anything_runs(tmp_path, command):
    p = subprocess.run(f"{sys.executable} -m navesc_drake {command} >&-", shell=True, cwd=tmp_path,
                       capture_output=False, stderr=subprocess.PIPE, text=True)
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert p.stderr.strip().splitlines() == [
        "navesc: error: standard output: is closed; to discard it, send it to /dev/null (>/dev/null)"]
    assert not (tmp_path / "o").exists()


# 2. SIGTERM and SIGKILL while a run stages its files ------------------------------------------------------

def test_sigterm_while_writing_cleans_up_like_ctrl_c(tmp_path, capsys, monkeypatch):
    """SIGTERM arrives while the animation is written (the CSV, the summary and the figure staged): the
    command ends with 143 and leaves nothing, neither the folder nor its staging folder."""
    import navesc_drake.app.animation as animation

    def terminated_while_writing(result, path, **kwargs):
        Path(path).write_bytes(b"GIF89a partial")
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)  # the handler runs before this ends
        pytest.fail("SIGTERM was not handled")

    def not_handled(signum, frame):  # this test's own: had navesc no handler, SIGTERM would end pytest
        raise RuntimeError("navesc did not handle SIGTERM")

    monkeypatch.setattr(animation, "animate", terminated_while_writing)
    before = signal.signal(signal.SIGTERM, not_handled)
    try:
        out = tmp_path / "o"
        code, _, err = run_cli(capsys, "run", "particle_static", "--duration", "0.5", "--quiet", "--out", out,
                               "--animate", out / "a.gif")
        assert signal.getsignal(signal.SIGTERM) is not_handled  # restored
    finally:
        signal.signal(signal.SIGTERM, before)
    assert code == TERMINATED and err.strip().splitlines() == ["navesc: terminated"]
    assert list(tmp_path.iterdir()) == []


def test_a_stale_staging_folder_of_a_killed_run_is_cleared_by_the_next_run(tmp_path, capsys, monkeypatch):
    """What a SIGKILL leaves (a staging folder named for a process that is gone) is removed by the next run
    into that place; a staging folder of a process still running, and the user's hidden files, are kept."""
    import navesc_drake.app.animation as animation
    from navesc_drake.app.output_folder import staging_prefix

    monkeypatch.setattr(animation, "animate", lambda result, path, **kwargs: Path(path).write_bytes(b"GIF89a"))
    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()
    stale = tmp_path / staging_prefix("o").replace(f"-{os.getpid()}-", f"-{gone.pid}-")
    stale = Path(str(stale) + "a1b2c3d4")
    stale.mkdir()
    (stale / "trajectory.csv").write_text("t,x\n" * 1000)
    stale_file = tmp_path / (staging_prefix("a.gif").replace(f"-{os.getpid()}-", f"-{gone.pid}-") + "e5f6g7h8.gif")
    stale_file.write_bytes(b"GIF89a")
    alive = tmp_path / (staging_prefix("o") + "zzzzzzzz")  # this very process: running
    alive.mkdir()
    (tmp_path / ".o.mine").mkdir()  # the user's: not of navesc's naming
    code, _, err = run_cli(capsys, "run", "particle_static", "--duration", "0.5", "--quiet", "--out", tmp_path / "o",
                           "--animate", tmp_path / "a.gif")
    assert code == 0, err
    assert _hidden(tmp_path) == sorted([alive.name, ".o.mine"])


@pytest.mark.slow
def test_sigterm_and_sigkill_of_a_real_run_with_an_animation(tmp_path):
    """The command line itself: SIGTERM during the animation leaves nothing; SIGKILL leaves its staging
    folder, which the next run into the same place removes."""
    def start_and_signal(sig):
        p = subprocess.Popen([*PYTHON, "run", "particle_static", "--duration", "30", "--quiet", "--out", "o",
                              "--animate", "o/a.gif"], cwd=tmp_path, stderr=subprocess.PIPE, text=True)
        for _ in range(600):  # the staging folder appears once the simulation is done
            if _hidden(tmp_path):
                break
            time.sleep(0.1)
        assert _hidden(tmp_path), "no staging folder appeared"
        p.send_signal(sig)
        return p.wait(60), p.stderr.read()

    code, err = start_and_signal(signal.SIGTERM)
    assert code == TERMINATED and "Traceback" not in err and err.strip().endswith("navesc: terminated"), (code, err)
    assert list(tmp_path.iterdir()) == []
    code, _ = start_and_signal(signal.SIGKILL)
    assert code == -signal.SIGKILL and len(_hidden(tmp_path)) == 1
    p = subprocess.run([*PYTHON, "run", "particle_static", "--duration", "0.5", "--quiet", "--out", "o"], cwd=tmp_path,
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert sorted(q.name for q in tmp_path.iterdir()) == ["o"]


# 3. names in other scripts ---------------------------------------------------------------------------------

def test_names_in_other_scripts_keep_their_own_folders_and_draw_without_warnings(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for name in ("源", "火"):
        Path(f"{name}.yaml").write_text(f"name: {name}\nduration: 0.2\n")
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            code, out, err = run_cli(capsys, "run", f"{name}.yaml", "--quiet")
        assert code == 0, err
        assert not [w for w in caught if "Glyph" in str(w.message) or "missing from" in str(w.message)]
        assert out.strip().endswith(f"-> {Path('out') / name}")
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == sorted(["火", "源"])
    assert json.loads((tmp_path / "out" / "源" / "summary.json").read_text())["scenario"] == "源"


def test_a_name_made_safe_keeps_names_apart_and_titles_take_it_literally():
    from navesc_drake.app.cli import safe_name
    from navesc_drake.app.plotting import figure_text

    assert safe_name("particle_static") == "particle_static"
    assert safe_name("a/b") != safe_name("a_b") and safe_name("a/b").startswith("a_b-")
    assert len(safe_name("n" * 300).encode()) <= 109 and safe_name("n" * 300) != safe_name("n" * 299)
    assert figure_text("cost $5")[0] == r"cost \$5"  # not mathtext
    assert figure_text("a\x01b")[0] == "aU+0001b"  # no font draws it: its code point


# 4. post-processing of many obstacles ----------------------------------------------------------------------

def _line_of_discs(n: int, spacing: float) -> str:
    discs = ", ".join(f"{{center: [{-450 + i * spacing:.3f}, 100.0], radius: 0.5}}" for i in range(n))
    return (f"name: line{n}\nworld:\n  workspace: {{center: [0, 0], radius: 1000}}\n  obstacles: [{discs}]\n"
            "start: [0, 500]\nduration: 2\n")


def test_the_gradient_flow_and_level_sets_of_500_obstacles_are_bounded_work():
    """500 discs on a line in a 1000 m workspace: the flow line took more than 590 s (4 million RK4 steps,
    each obstacle in Python); now at most MAX_FLOW_STEPS steps, every obstacle at once."""
    from navesc_drake.analysis.gradient_flow import MAX_FLOW_STEPS, gradient_flow_path
    from navesc_drake.app.plotting import phi_grid
    from navesc_drake.config.loading import parse_scenario

    sc = parse_scenario(_line_of_discs(500, 1.8))
    m, f = sc.make_obstacle_map(), sc.make_source_field()
    path = _within(60, lambda: gradient_flow_path(m, f, sc.start))
    assert 1 <= len(path) <= MAX_FLOW_STEPS + 1 and np.all(np.isfinite(path))
    X, Y, Z = _within(60, lambda: phi_grid(m, f, sc.make_world()))
    assert Z.shape == (300, 300) and np.isfinite(Z).any()


@pytest.mark.slow
def test_a_run_of_500_obstacles_writes_its_figure_in_bounded_time(tmp_path, capsys):
    path = tmp_path / "line.yaml"
    path.write_text(_line_of_discs(500, 1.8))
    code, _, err = _within(240, lambda: run_cli(capsys, "run", path, "--quiet", "--out", tmp_path / "o"))
    assert code == 0, err
    assert (tmp_path / "o" / "trajectory.png").stat().st_size > 10_000


# 5. a run predicted to take long says so when it starts ----------------------------------------------------

@pytest.mark.slow
def test_a_long_run_says_so_before_it_starts(tmp_path):
    path = tmp_path / "slow.yaml"
    path.write_text("simulator: {max_step_size: 1.0e-5}\nduration: 100\n")  # 1e7 steps, 5e4 a 0.5 s chunk
    p = subprocess.Popen([*PYTHON, "run", str(path), "--quiet", "--out", str(tmp_path / "o")], cwd=tmp_path,
                         stderr=subprocess.PIPE, text=True)
    try:
        line = _within(60, p.stderr.readline)
    finally:
        p.terminate()
        p.wait(60)
    assert line.startswith(f"navesc: note: {path}: simulator.max_step_size: this run may take about ")
    assert "(1e+07 integrator steps: duration / simulator.max_step_size = 100 / 1e-05); running anyway" in line
    assert p.returncode == TERMINATED and not (tmp_path / "o").exists()  # SIGTERM: cleaned up


def test_the_prediction_names_the_field_responsible():
    from navesc_drake.config.loading import parse_scenario, load_scenario
    from navesc_drake.sim.cost import LONG_RUN_S, predict_wall_time

    assert predict_wall_time(load_scenario("particle_static")).seconds < LONG_RUN_S
    for text, field in [("source: {noise_std: 0.01, noise_period: 1.0e-6}\nduration: 10\n", "source.noise_period"),
                        ("robot: !Mecanum {time_constant: 1.0e-6}\nduration: 10\n", "robot.time_constant"),
                        ("esc: {omega: 200.0}\nduration: 3.0e+4\nlog_period: 0.02\n", "duration")]:
        estimate = predict_wall_time(parse_scenario(text))
        assert estimate.seconds >= LONG_RUN_S and estimate.field == field, (text, estimate)


# 6. validating 500 obstacles and 50,000 waypoints ------------------------------------------------------------

@pytest.mark.slow
def test_validating_500_obstacles_and_50000_waypoints_is_vectorised():
    """Each waypoint was checked against each obstacle in Python (67 s for `navesc show`)."""
    from navesc_drake.config.obstacles import Disc, Ellipse
    from navesc_drake.config.scenario import Scenario, SourceConfig, WorkspaceConfig, WorldConfig
    from navesc_drake.config.validation import validate

    obstacles = [Disc([-450 + 1.8 * i, 100.0], 0.5) if i % 2 else Ellipse([-450 + 1.8 * i, 100.0], [0.5, 0.3])
                 for i in range(500)]
    a = np.linspace(0, 2 * np.pi, 50_000)
    waypoints = np.column_stack([50 * np.cos(a), 50 * np.sin(a)]).round(4).tolist()
    sc = Scenario(world=WorldConfig(workspace=WorkspaceConfig(radius=1000.0), obstacles=obstacles),
                  source=SourceConfig(waypoints=waypoints, speed=1.0), start=[0.0, 500.0])
    _within(30, lambda: validate(sc))
    sc.source.waypoints[49_999] = list(obstacles[7].center)  # inside an obstacle: named, as before
    with pytest.raises(ValueError) as err:
        _within(30, lambda: validate(sc))
    assert str(err.value).endswith(f"source.waypoints[49999]: {obstacles[7].center} is inside world.obstacles[7]")


# 7. a value shown as written ------------------------------------------------------------------------------

def test_a_wrong_type_shows_the_value_as_written(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text("stop_when_reached: 1\n")
    code, _, err = run_cli(capsys, "show", path)
    assert code == 2
    assert one_error_line(err) == f"navesc: error: {path}: stop_when_reached: expected true or false, got 1"


# 8. Python tags and a variant's tag on a scalar -------------------------------------------------------------

@pytest.mark.parametrize("text, field, problem", [
    ('name: !!python/object/apply:os.system ["touch EXECUTED"]\n', "name",
     "a Python tag (!!python/object/apply:os.system) is not allowed: the file is data, and nothing in it is run"),
    ("esc: {alpha: !!python/name:os.system }\n", "esc.alpha", "a Python tag (!!python/name:os.system) is not allowed"),
    ("esc: {loop: !Paper 5}\n", "esc.loop", "a type tag (!Paper) takes a mapping of its fields, as !Paper {}"),
])
def test_tags_that_are_not_data_are_named_with_their_field(tmp_path, capsys, monkeypatch, text, field, problem):
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "s.yaml"
    path.write_text(text)
    code, _, err = run_cli(capsys, "run", path, "--out", tmp_path / "o")
    line = one_error_line(err)
    assert code == 2 and line.startswith(f"navesc: error: {path}: {field}: {problem}") and "syntax" not in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]  # nothing run, nothing written


# 9. a very long name -----------------------------------------------------------------------------------------

def test_a_300_character_name_makes_a_folder_and_a_default_folder_error_does_not_blame_out(tmp_path, capsys,
                                                                                           monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("long.yaml").write_text("name: " + "n" * 300 + "\nduration: 0.2\n")
    code, _, err = run_cli(capsys, "run", "long.yaml", "--quiet")
    assert code == 0, err
    (folder,) = (tmp_path / "out").iterdir()
    assert folder.name.startswith("n" * 100 + "-") and (folder / "summary.json").exists()
    Path("short.yaml").write_text("name: x\nduration: 0.2\n")
    Path("elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")
    Path("out").write_text("a file where the default folder would go")
    code, _, err = run_cli(capsys, "run", "../short.yaml", "--quiet")
    line = one_error_line(err)
    assert code == 2 and ": --out:" not in line and "the output folder out/NAME" in line and "out on the way is a file" in line
    assert sorted(p.name for p in Path(".").iterdir()) == ["out"]


# 10. output paths checked before anything runs --------------------------------------------------------------

def _never(*args, **kwargs):
    pytest.fail("ran although an output path cannot be written")


def test_output_paths_are_checked_before_the_simulation(tmp_path, capsys, monkeypatch):
    import navesc_drake.analysis.benchmark as benchmark
    import navesc_drake.app.sweep as sweep
    import navesc_drake.sim.simulation as simulation

    for module, name in ((simulation, "simulate"), (benchmark, "run_benchmark"), (sweep, "execute")):
        monkeypatch.setattr(module, name, _never)
    (tmp_path / "d").mkdir()
    (tmp_path / "d" / "link").symlink_to(tmp_path / "missing")
    (tmp_path / "afile").write_text("mine")
    spec = tmp_path / "spec.yaml"
    spec.write_text("base: particle_static\nduration: 1\nworlds: {count: 1}\n")
    for argv, expected in [
        (["run", "particle_static", "--out", tmp_path / "o", "--html", tmp_path / "d" / "link" / "r.html"],
         f"{tmp_path / 'd' / 'link' / 'r.html'}: --html: {tmp_path / 'd' / 'link'} on the way is a symbolic link to a missing target"),
        (["run", "particle_static", "--out", tmp_path / "afile" / "o"],
         f"{tmp_path / 'afile' / 'o'}: --out: {tmp_path / 'afile'} on the way is a file, not a folder"),
        (["bench", "--quick", "--out", tmp_path / "afile" / "b"], "--out: "),
        (["sweep", spec, "--out", tmp_path / "afile" / "s"], "--out: "),
        (["diagram", "particle_static", "--out", tmp_path / "afile" / "d.svg"], "--out: "),
    ]:
        code, _, err = run_cli(capsys, *argv)
        line = one_error_line(err)
        assert code == 2 and expected in line and "on the way is" in line, line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile", "d", "spec.yaml"]
    assert (tmp_path / "afile").read_text() == "mine"


# 11. a moving source's path through an obstacle -------------------------------------------------------------

@pytest.mark.parametrize("obstacle", ["{center: [0, 1], radius: 0.3}",
                                      "!Ellipse {center: [0, 1], semi_axes: [0.05, 0.6], angle_deg: 30}"])
def test_a_source_path_through_an_obstacle_is_refused(tmp_path, capsys, obstacle):
    path = tmp_path / "s.yaml"
    path.write_text(f"world: {{obstacles: [{obstacle}]}}\nsource: {{position: [-1, 1], waypoints: [[1, 1]], "
                    "speed: 0.5}\nduration: 4\n")
    code, _, err = run_cli(capsys, "run", path, "--quiet", "--out", tmp_path / "o")
    assert code == 2 and one_error_line(err) == (
        f"navesc: error: {path}: source.waypoints[0]: the source's path from [-1.0, 1.0] to [1.0, 1.0] crosses "
        "world.obstacles[0]")
    assert not (tmp_path / "o").exists()


def test_the_tracking_prediction_has_no_complex_numbers_outside_the_free_space():
    from navesc_drake.model.averaging import hessian_at_source

    with pytest.raises(ValueError, match="not in the free space"):
        hessian_at_source((1.0, 1.0), -0.5, 6.0)


# 12. overlaps the outline samples miss ------------------------------------------------------------------------

@pytest.mark.parametrize("obstacles", [
    # two thin ellipses crossing: 2 mm wide, their outline samples 8.7 mm apart
    "[!Ellipse {center: [1.003, 1], semi_axes: [1.0, 0.001]}, !Ellipse {center: [1.003, 1], semi_axes: [1.0, 0.001], "
    "angle_deg: 90}]",
    # a large disc dipping 0.1 mm into a long thin ellipse, between both outlines' samples
    "[!Ellipse {center: [0, 0], semi_axes: [50.0, 0.01]}, {center: [0.1, 100.0099], radius: 100.0}]",
])
def test_overlaps_between_outline_samples_are_found(tmp_path, capsys, obstacles):
    path = tmp_path / "s.yaml"
    path.write_text(f"world: {{workspace: {{radius: 300}}, obstacles: {obstacles}}}\nsource: {{position: [0, -50]}}\n"
                    "start: [0, -100]\n")
    code, _, err = run_cli(capsys, "show", path)
    assert code == 2 and one_error_line(err) == (
        f"navesc: error: {path}: world.obstacles[1]: obstacle overlaps world.obstacles[0] (the navigation function "
        "needs disjoint closed obstacles)")


def test_the_exact_overlap_margin_matches_the_closed_forms():
    from navesc_drake.model.disc import DiscObstacle
    from navesc_drake.model.ellipse import EllipseObstacle
    from navesc_drake.model.shapes import containment_margin, overlap_margin

    a, b = DiscObstacle((0.0, 0.0), 1.0), DiscObstacle((3.0, 0.0), 0.5)  # gap 1.5: min |p - c_b|^2 / r_b^2 - 1
    assert overlap_margin([a], [b])[0] == pytest.approx(2.0**2 / 0.25 - 1.0, rel=1e-12)
    e = EllipseObstacle((0.0, 0.0), (2.0, 0.5), math.radians(30))
    assert containment_margin([e], (0.0, 0.0), 3.0)[0] == pytest.approx(1.0 - 4.0 / 9.0, rel=1e-12)  # the hard case
    assert overlap_margin([e], [DiscObstacle((0.0, 0.0), 0.1)])[0] == pytest.approx(-1.0)  # contains its centre


# 13. touching obstacles --------------------------------------------------------------------------------------

def test_touching_obstacles_are_refused_as_touching_the_wall_is(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text("world: {obstacles: [{center: [0, 1], radius: 0.5}, "
                    "{center: [0.7071067811865476, 1.7071067811865475], radius: 0.5}]}\n")
    code, _, err = run_cli(capsys, "run", path, "--out", tmp_path / "o")
    assert code == 2 and one_error_line(err) == (
        f"navesc: error: {path}: world.obstacles[1]: obstacle touches world.obstacles[0] (the navigation function "
        "needs disjoint closed obstacles)")
    c = 1.6 / math.sqrt(2.0)  # a disc of radius 1.4 touching the wall of radius 3 at 45 degrees, between samples
    path.write_text(f"world: {{obstacles: [{{center: [{c!r}, {c!r}], radius: 1.4}}]}}\n")
    code, _, err = run_cli(capsys, "run", path, "--out", tmp_path / "o")
    assert code == 2 and one_error_line(err) == (
        f"navesc: error: {path}: world.obstacles[0]: obstacle at [{c!r}, {c!r}] touches the wall (every obstacle must "
        "lie strictly inside it)")
    assert not (tmp_path / "o").exists()


# 14. a sweep warns as a run does ------------------------------------------------------------------------------

def test_a_sweep_of_undiscoverable_worlds_warns_once(tmp_path, capsys, monkeypatch):
    import navesc_drake.app.sweep as sweep

    monkeypatch.setattr(sweep, "_run_locally", lambda args, workers, progress: [sweep.run_one(*a) for a in args])
    spec = tmp_path / "spec.yaml"
    spec.write_text("base: particle_static\nduration: 0.1\nworlds: {count: 2, generator: {unknown: true}}\n"
                    "grid: {C: [-10.0, -8.0]}\n")
    code, _, err = run_cli(capsys, "sweep", spec, "--out", tmp_path / "o", "--quiet")
    assert code == 0, err
    assert err.strip().splitlines() == [
        f"navesc: warning: {spec}: some obstacles are unknown and detection is !NoDetection: they are never discovered"]


def test_a_thin_obstacle_crossed_within_one_step_is_a_collision(tmp_path, capsys):
    # the probe circles p_hat = (0, 2.5) at alpha = 0.07 and is at its top, (0, 2.57), at omega t = pi; an
    # ellipse 1 mm wide there, unknown to the agent, is crossed in 0.4 ms, inside one 20 ms step
    path = tmp_path / "thin.yaml"
    path.write_text("name: thin\nworld:\n  obstacles:\n"
                    "    - !Ellipse {center: [0.0, 2.57], semi_axes: [0.0005, 0.02], known: false}\n"
                    "start: [0.0, 2.5]\nduration: 0.5\n")
    code, out, err = run_cli(capsys, "run", path, "--quiet", "--out", tmp_path / "o")
    assert code == 0 and "thick" not in err  # a result, not an error, and no warning about thin shapes
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    entry = (math.pi - math.asin(0.0005 / 0.07)) / 40.0  # where the probe's x falls to the ellipse's half-width
    assert s["status"] == "collided" and s["collided"] and s["min_clearance_m"] <= 1e-9
    assert abs(s["stop_time_s"] - entry) < 2e-4  # the centre drifts a little in 78 ms


def test_maps_grown_from_k0_take_the_k1_function_by_default_and_the_paper_scenarios_say_0_1():
    from navesc_drake import load_scenario, parse_scenario

    assert parse_scenario("navigation: {k: 0.0, k_policy: !Adaptive {}}\n").make_obstacle_map().k0_weight == 1.0
    for name in ("mecanum_unknown", "mecanum_unknown_sampled", "omni_unknown", "omni_unknown_increment",
                 "particle_unknown"):
        assert load_scenario(name).navigation.k0_weight == 0.1, name
