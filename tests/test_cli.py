"""The navesc command line: the main job, its outputs, and one clear line for every bad input."""

import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from navesc_drake.app.cli import main

GOOD = (
    "world:\n"
    "  workspace: {center: [0, 0], radius: 3}\n"
    "  obstacles: [{center: [1, 1], radius: 0.3}]\n"
    "start: [0, 2.5]\n"
)

BAD = {
    "missing file": (None, "no such file"),
    "yaml syntax": ("world: [1, 2\n", "YAML syntax error"),
    "unknown key": ("wrld: {}\n", "wrld: unknown key"),
    "misspelt key": ("esc: {omgea: 40}\n", "esc.omgea: unknown key"),
    "misspelt nested key": ("world: {obstacles: [{centre: [1, 1], radius: 0.2}]}\n", "world.obstacles[0].centre: unknown key"),
    "wrong type": ("esc: {omega: fast}\n", "esc.omega: expected a number"),
    "wrong shape": ("start: [1, 2, 3]\n", "start: expected 2 numbers"),
    "not a list": ("world: {obstacles: 3}\n", "world.obstacles: expected a list"),
    "overlapping obstacles": ("world: {obstacles: [{center: [0, 1], radius: 0.5}, {center: [0.6, 1], radius: 0.5}]}\n", "world.obstacles[1]: obstacle overlaps world.obstacles[0]"),
    "obstacle leaves workspace": ("world: {obstacles: [{center: [2.9, 0], radius: 0.5}]}\n", "world.obstacles[0]: obstacle at"),
    "start in obstacle": ("world: {obstacles: [{center: [0, 2.5], radius: 0.2}]}\n", "start: [0.0, 2.5] is inside world.obstacles[0]"),
    "start outside": ("start: [4, 0]\n", "start: [4.0, 0.0] is outside the workspace"),
    "source in obstacle": ("world: {obstacles: [{center: [0, 0.1], radius: 0.2}]}\n", "source.position: [0.0, 0.0] is inside"),
    "source outside": ("source: {position: [0, -3.5]}\n", "source.position: [0.0, -3.5] is outside"),
    "k zero": ("navigation: {k: 0}\n", "navigation.k: must be positive"),
    "k negative": ("navigation: {k: -2}\n", "navigation.k: must be positive"),
    "alpha": ("esc: {alpha: 0}\n", "esc.alpha: must be positive"),
    "omega": ("esc: {omega: -40}\n", "esc.omega: must be positive"),
    "h": ("esc: {h: 0}\n", "esc.h: must be positive"),
    "duration in file": ("duration: -5\n", "duration: must be positive"),
    "integrator": ("simulator: {integration_scheme: rk99}\n", "simulator.integration_scheme: unknown scheme"),
    "unknown robot type": ("robot: !Tank {}\n", "robot: unknown type !Tank; one of !Particle, !Mecanum, !Omni"),
    "unknown loop type": ("esc: {loop: !Fast {}}\n", "esc.loop: unknown type !Fast"),
    "unknown k policy": ("navigation: {k_policy: !Random {}}\n", "navigation.k_policy: unknown type !Random"),
    "barrier gap": ("navigation: {k: 0, k_policy: !Adaptive {barrier_gap: -1e-11}}\n",
                    "navigation.k_policy.barrier_gap: must be in [0, 1)"),
    "variant given as a string": ("detection: proximity\n", "detection: expected one of !NoDetection, !Proximity, !Lidar"),
    "field of another variant": ("esc: {loop: !Paper {speed: 0.1}}\n", "esc.loop.speed: unknown key"),
    "bad variant field": ("esc: {loop: !Normalized {speed: -1}}\n", "esc.loop.speed: must be positive"),
    "bad footprint": ("robot: !Omni {footprint: !Circle {radius: 0}}\n", "robot.footprint.radius: must be from 1e-6 to 1e2 m"),
    # non-finite, overflowing and meaningless values, alone and together
    "nan ellipse angle": ("world: {obstacles: [!Ellipse {center: [1, 1], semi_axes: [0.3, 0.2], angle_deg: .nan}]}\n",
                          "world.obstacles[0].angle_deg: must be finite"),
    "nan heading": ("robot: !Mecanum {heading_deg: .nan}\n", "robot.heading_deg: must be finite"),
    "nan accuracy": ("simulator: {accuracy: .nan}\n", "simulator.accuracy: must be in (0, 1)"),
    "negative accuracy": ("simulator: {accuracy: -1}\n", "simulator.accuracy: must be in (0, 1)"),
    "zero accuracy": ("simulator: {accuracy: 0}\n", "simulator.accuracy: must be in (0, 1)"),
    "huge workspace": ("world: {workspace: {radius: 1.0e+308}}\n", "world.workspace.radius: must be at most"),
    "huge omega": ("esc: {omega: 1.0e+308}\n", "esc.omega: must be at most"),
    "huge alpha": ("esc: {alpha: 1.0e+308}\n", "esc.alpha: must be at most"),
    "huge C": ("esc: {C: -1.0e+308}\n", "esc.C: |C| must be at most"),
    "huge h": ("esc: {h: 1.0e+308}\n", "esc.h: must be at most"),
    "huge q": ("source: {q: [1.0e+308, 1]}\n", "source.q[0]: must be at most"),
    "log period longer than a dither period": ("log_period: 100\n", "log_period: must be at most the dither period"),
    "aliasing sample ratio": ("esc: {loop: !Sampled {sample_ratio: 0.5}}\n", "esc.loop.sample_ratio: must be at least 2"),
    "shifted start time": ("simulator: {start_time: -5}\n", "simulator.start_time: runs start at t = 0"),
    "footprint touches at t = 0": ("world: {obstacles: [{center: [0.6, 2.4], radius: 0.2}]}\nrobot: !Mecanum {}\n",
                                   "start: the robot at t = 0"),
    "unicycle steering its axle": ("robot: !Unicycle {offset: 0.0}\n", "robot.offset: must be from 1e-3 to 10 m ahead"),
    "inflated map overlaps": ("world: {obstacles: [{center: [1, 0], radius: 0.3}, {center: [1.8, 0], radius: 0.3}]}\n"
                              "navigation: {inflation: 0.15}\n", "inflated by navigation.inflation overlaps"),
    "k too large": ("navigation: {k: 400}\n", "navigation.k: at most 100"),
    "duplicate key": ("esc: {alpha: 0.1}\nesc: {alpha: 0.2}\n", "esc: duplicate key (at line 1 and line 2)"),
    "alias bomb": ("".join(f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 9 if i else ["1"] * 9) + "]\n" for i in range(7))
                   + "description: *l6\n", "expands to more than"),
    "empty file": ("", "the file is empty"),
    "comment-only file": ("# nothing here\n", "the file is empty"),
    "not a mapping": ("- 1\n- 2\n", "<top level>: expected a mapping of fields"),
    "obstacle without centre": ("world: {obstacles: [{radius: 0.3}]}\n", "world.obstacles[0].center: missing"),
    # the forms of files written before variants were tags: one line that says how to write the new form
    "old robot model": ("robot: {model: mecanum}\n", "robot.model: the old form; write robot as !Particle {}, !Mecanum"),
    "old sample ratio": ("esc: {sample_ratio: 10}\n", "esc.sample_ratio: the old form; write the sampled ESC as esc.loop: !Sampled"),
    "old loop string": ("esc: {loop: normalized}\n", "esc.loop: the old form; write esc.loop as !Paper {}"),
    "old k policy string": ("navigation: {k_policy: adaptive}\n", "navigation.k_policy: the old form; write navigation.k_policy as"),
    "old detection model": ("detection: {model: lidar}\n", "detection.model: the old form; write detection as"),
    "old footprint shape": ("robot: {footprint: {shape: circle}}\n", "robot.footprint.shape: the old form"),
    "old ellipse": ("world: {obstacles: [{center: [1, 1], semi_axes: [0.3, 0.2]}]}\n", "world.obstacles[0]: the old form; write an ellipse as !Ellipse"),
}


def run_cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_one_line_exit_2_nothing_written(case, tmp_path, capsys):
    text, expected = BAD[case]
    path = tmp_path / "scenario.yaml"
    if text is not None:
        path.write_text(text)
    out = tmp_path / "out"
    code, _, err = run_cli(capsys, "run", path, "--out", out)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"navesc: error: {path}: ")
    assert expected in lines[0]
    assert "Traceback" not in err
    assert not out.exists()


@pytest.mark.parametrize("duration", ["0", "-1", "abc"])
def test_bad_duration(duration, tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["run", "particle_static", "--duration", duration, "--out", str(tmp_path / "o")])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--duration" in err[0]
    assert not (tmp_path / "o").exists()


def test_unknown_scenario_name(capsys):
    code, _, err = run_cli(capsys, "show", "particle_statik")
    assert code == 2 and "particle_statik: not a bundled scenario" in err


@pytest.mark.slow
def test_warning_and_run(tmp_path, capsys):
    path = tmp_path / "hot.yaml"
    path.write_text(GOOD + "esc: {C: -30}\n")
    code, out, err = run_cli(capsys, "run", path, "--duration", "2", "--out", tmp_path / "o", "--quiet")
    assert code == 0
    assert "warning" in err and "|C| = 30 is not << h = 20" in err
    assert (tmp_path / "o" / "summary.json").exists()


def test_run_writes_csv_summary_and_figure(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    out = tmp_path / "run"
    code, stdout, _ = run_cli(capsys, "run", path, "--duration", "5", "--out", out)
    assert code == 0 and "reached=False" in stdout
    with open(out / "trajectory.csv") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    assert header[:6] == ["t", "x", "y", "px", "py", "phi"]
    data = np.array(rows[1:], dtype=float)
    assert data[0, 0] == 0.0 and data[-1, 0] == pytest.approx(5.0)
    assert data[0, 3:5].tolist() == [0.0, 2.5]  # the ESC centre starts at the start point
    summary = json.loads((out / "summary.json").read_text())
    for key in ("reached", "final_error_m", "time_to_reach_s", "min_clearance_m", "collided"):
        assert key in summary
    assert summary["final_error_m"] == pytest.approx(np.hypot(data[-1, 3], data[-1, 4]), abs=1e-8)
    png = (out / "trajectory.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20000
    assert sorted(p.name for p in out.iterdir()) == [".navesc-outputs", "summary.json", "trajectory.csv",
                                                      "trajectory.png"]
    assert (out / ".navesc-outputs").read_text().split() == ["run", "summary.json", "trajectory.csv",
                                                             "trajectory.png"]


def test_list_and_show(capsys):
    code, out, _ = run_cli(capsys, "list")
    assert code == 0 and "particle_static" in out and "particle_moving" in out
    code, out, _ = run_cli(capsys, "show", "particle_moving")
    assert code == 0 and "speed: 0.2" in out and "omega: 40.0" in out


def test_diagram_svg(tmp_path, capsys):
    code, _, _ = run_cli(capsys, "diagram", "particle_static", "--out", tmp_path / "d.svg")
    assert code == 0
    svg = (tmp_path / "d.svg").read_text()
    for name in ("source_sensor", "navigation_function", "high_pass_filter", "demodulator_integrator", "particle"):
        assert name in svg
    code, _, err = run_cli(capsys, "diagram", "particle_static", "--out", tmp_path / "d.pdf")
    assert code == 2 and len(err.strip().splitlines()) == 1


@pytest.mark.slow
def test_python_dash_m_and_console_script(tmp_path):
    """The installed entry points: a bad file through `python -m navesc_drake` gives no traceback."""
    path = tmp_path / "bad.yaml"
    path.write_text("esc: {alpha: -1}\n")
    p = subprocess.run([sys.executable, "-m", "navesc_drake", "run", str(path), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert p.stderr.strip().endswith("esc.alpha: must be positive, got -1")
    assert not (tmp_path / "o").exists()
    p = subprocess.run([sys.executable, "-m", "navesc_drake", "list"], capture_output=True, text=True)
    assert p.returncode == 0 and "particle_static" in p.stdout


@pytest.mark.slow
def test_run_with_averaged(tmp_path, capsys):
    out = tmp_path / "avg"
    code, _, _ = run_cli(capsys, "run", "particle_static", "--duration", "3", "--with-averaged", "--out", out)
    assert code == 0
    with open(out / "trajectory.csv") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    assert {"px_av", "py_av", "deviation"} <= set(header)
    data = np.array(rows[1:], dtype=float)
    i, j = header.index("px_av"), header.index("px")
    assert data[0, i] == data[0, j] == 0.0  # same start
    dev = np.hypot(data[:, i] - data[:, j], data[:, i + 1] - data[:, j + 1])
    assert 0 < dev.max() < 0.01
    summary = json.loads((out / "summary.json").read_text())
    assert summary["averaged_model"]["max_deviation_m"] == pytest.approx(dev.max(), abs=1e-7)


@pytest.mark.slow
def test_linearize_text(capsys):
    code, out, _ = run_cli(capsys, "linearize", "particle_static")
    assert code == 0 and "Floquet exponents" in out and "closed form" in out


@pytest.mark.slow
def test_bench_quick(tmp_path, capsys):
    """`navesc bench --quick` runs the whole table (Drake paths, scipy, the discretised ESC) and writes its files;
    the numbers are the benchmark's, not asserted here, except what must hold whatever the machine."""
    code, out, _ = run_cli(capsys, "bench", "--quick", "--no-scaling", "--no-scenarios", "--json",
                           "--out", tmp_path / "b")
    assert code == 0
    data = json.loads(out)
    families = {r["family"] for r in data["rows"]}
    assert {"drake fast RK5", "scipy RK45", "scipy DOP853", "scipy LSODA", "drake discrete ESC"} <= families
    # the fast path and scipy agree with the reference to the target somewhere on their curves
    assert data["time_at_target_s"]["drake fast RK5"] is not None or data["time_at_target_s"]["drake fast RK5 fixed"] is not None
    assert data["time_at_target_s"]["scipy RK45"] is not None or data["time_at_target_s"]["scipy LSODA"] is not None
    assert data["speedup"] > 0
    assert (tmp_path / "b" / "work_precision.png").stat().st_size > 10000
    assert json.loads((tmp_path / "b" / "bench.json").read_text())["rows"]
    logged = data["logged"]  # simulate() and scipy, both logging: every row logged the same samples
    assert {r["samples"] for r in logged["rows"]} == {6001}
    assert logged["at_error"]["0.0001"]["project_s"] is not None


def test_binary_file_is_one_line(tmp_path, capsys):
    path = tmp_path / "scenario.yaml"
    path.write_bytes(bytes(range(256)) * 8)
    code, _, err = run_cli(capsys, "run", path, "--out", tmp_path / "out")
    assert code == 2 and len(err.strip().splitlines()) == 1 and "cannot read" in err
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_too_many_obstacles_is_one_line(tmp_path, capsys):
    xs = np.arange(-2.4, 2.41, 0.1)
    discs = [f"{{center: [{x:.2f}, {y:.2f}], radius: 0.01}}" for x in xs for y in xs if np.hypot(x, y) < 2.0][:501]
    path = tmp_path / "scenario.yaml"
    path.write_text("world:\n  obstacles: [" + ", ".join(discs) + "]\nstart: [0.0, 2.5]\n")
    code, _, err = run_cli(capsys, "run", path, "--out", tmp_path / "out")
    assert code == 2 and "world.obstacles: at most 500 obstacles, got 501" in err


@pytest.mark.slow
def test_a_name_never_leaves_out(tmp_path):
    (tmp_path / "evil.yaml").write_text("name: ../../../evil/x\n")
    p = subprocess.run([sys.executable, "-m", "navesc_drake", "run", "evil.yaml", "--duration", "1", "--quiet"],
                       cwd=tmp_path, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    written = [q for q in tmp_path.rglob("summary.json")]
    assert len(written) == 1 and written[0].parent.parent == tmp_path / "out"


def test_out_must_name_a_folder(tmp_path, capsys):
    code, _, err = run_cli(capsys, "run", "particle_static", "--out", "")
    assert code == 2 and "--out: must name a folder" in err


@pytest.mark.slow
def test_a_closed_pipe_is_no_traceback():
    p = subprocess.run(f"{sys.executable} -m navesc_drake list | head -1", shell=True, capture_output=True, text=True)
    assert p.stdout.count("\n") == 1 and "Traceback" not in p.stderr and "Error" not in p.stderr


@pytest.mark.slow
def test_an_output_folder_keeps_what_navesc_did_not_write(tmp_path, capsys):
    out = tmp_path / "d"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    (out / "replay.html").write_text("mine too")
    assert run_cli(capsys, "run", "particle_static", "--duration", "1", "--quiet", "--out", out)[0] == 0
    assert (out / "notes.txt").read_text() == "mine" and (out / "replay.html").read_text() == "mine too"
    assert run_cli(capsys, "run", "particle_static", "--duration", "1", "--quiet", "--out", out, "--html")[0] == 0
    assert (out / "replay.html").read_text() != "mine too"  # asked for: written over
    assert run_cli(capsys, "run", "particle_static", "--duration", "1", "--quiet", "--out", out)[0] == 0
    assert not (out / "replay.html").exists() and (out / "notes.txt").exists()  # navesc's own stale replay


@pytest.mark.parametrize("name, text, owner", [
    ("results.csv", "point,seed\n", "`navesc sweep` (results.csv)"),  # written before manifests existed
    (".navesc-outputs", "bench\nbench.json\nwork_precision.png\n", "`navesc bench` (bench.json)"),
])
def test_an_output_folder_of_another_command_is_refused_before_the_run(tmp_path, capsys, name, text, owner):
    out = tmp_path / "theirs"
    out.mkdir()
    (out / name).write_text(text)
    code, _, err = run_cli(capsys, "run", "particle_static", "--duration", "1", "--quiet", "--out", out)
    assert code == 2 and f"--out: holds the outputs of {owner}" in err
    assert sorted(p.name for p in out.iterdir()) == [name]


@pytest.mark.slow
def test_a_folder_in_the_way_stops_the_commit_before_any_file_moves(tmp_path, capsys):
    out = tmp_path / "d"
    assert run_cli(capsys, "run", "particle_static", "--duration", "1", "--quiet", "--out", out)[0] == 0
    before = (out / "trajectory.csv").read_bytes()
    (out / "trajectory.png").unlink()
    (out / "trajectory.png").mkdir()
    code, _, err = run_cli(capsys, "run", "particle_static", "--duration", "2", "--quiet", "--out", out)
    assert code == 2 and "trajectory.png: a folder of that name is in the way" in err
    assert (out / "trajectory.csv").read_bytes() == before
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no staging folder left


def test_the_replay_may_not_be_the_output_folder(tmp_path, capsys):
    out = tmp_path / "o.html"
    code, _, err = run_cli(capsys, "run", "particle_static", "--duration", "1", "--quiet", "--out", out, "--html", out)
    assert code == 2 and "--html: is the output folder itself (--out)" in err and not out.exists()


@pytest.mark.slow
def test_paths_the_system_refuses_are_one_line(tmp_path):
    long_name = "w" * 300 + ".yaml"
    p = subprocess.run([sys.executable, "-m", "navesc_drake", "show", long_name], cwd=tmp_path, capture_output=True,
                       text=True)
    assert p.returncode == 2 and "File name too long" in p.stderr and p.stderr.count("\n") == 1
    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}  # stdout buffered, as in a shell
    p = subprocess.run(f"{sys.executable} -m navesc_drake list > /dev/full", shell=True, capture_output=True,
                       text=True, env=env)
    assert p.returncode == 2 and "No space left on device" in p.stderr and p.stderr.count("\n") == 1


@pytest.mark.slow
def test_nesting_and_misplaced_tags_are_named(tmp_path, capsys):
    for text, expected in [
        ("start: " + "[" * 70 + "]" * 70 + "\n", "nested more than 64 levels deep"),
        ("start: " + "[" * 3000 + "]" * 3000 + "\n", "nested more than 64 levels deep"),
        ("navigation: !Fixed {k: 6.0}\n", "navigation: a type tag (!Fixed) is not allowed here"),
        ("!Disc\nname: x\n", "<top level>: a type tag (!Disc) is not allowed here"),
    ]:
        path = tmp_path / "s.yaml"
        path.write_text(text)
        code, _, err = run_cli(capsys, "show", path)
        assert code == 2 and expected in err and err.count("\n") == 1, err


def test_linearize_leaves_the_noise_out_and_names_a_small_k(tmp_path, capsys):
    path = tmp_path / "noisy.yaml"
    path.write_text("source: {noise_std: 0.01}\nduration: 5.0\n")
    code, out, err = run_cli(capsys, "linearize", path, "--json")
    data = json.loads(out)
    assert code == 0 and "without the measurement noise" in data["model"]["floquet"]
    assert all(np.isfinite(v) for pair in data["floquet_exponents"] for v in pair)
    path.write_text("navigation: {k: 0.5}\nduration: 5.0\n")
    code, _, err = run_cli(capsys, "linearize", path)
    assert code == 2 and "navigation.k: k = 0.5 < 1" in err


@pytest.mark.slow
def test_extras_outside_the_folder_arrive_whole_with_the_usual_permissions(tmp_path, capsys):
    out, elsewhere = tmp_path / "o", tmp_path / "extras" / "deep"
    code, _, err = run_cli(capsys, "run", "particle_static", "--duration", "1", "--quiet", "--out", out,
                           "--html", elsewhere / "r.html")
    assert code == 0, err
    assert sorted(p.name for p in elsewhere.iterdir()) == ["r.html"]  # no staging file left beside it
    umask = os.umask(0)
    os.umask(umask)
    assert (elsewhere / "r.html").stat().st_mode & 0o777 == 0o666 & ~umask
    assert (out / "trajectory.csv").stat().st_mode & 0o777 == 0o666 & ~umask


def test_a_name_too_long_for_the_system_names_its_flag(tmp_path, capsys):
    code, _, err = run_cli(capsys, "run", "particle_static", "--duration", "1", "--quiet",
                           "--out", tmp_path / ("w" * 300))
    assert code == 2 and "--out: cannot use: File name too long" in err


@pytest.mark.slow
def test_a_long_value_is_quoted_short_and_a_huge_file_is_refused_unread(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text("name: [" + ", ".join(["1"] * 100_000) + "]\n")
    code, _, err = run_cli(capsys, "show", path)
    assert code == 2 and "name: expected a string, got [1, 1," in err and err.rstrip().endswith("...")
    assert len(err) < 300
    with open(path, "wb") as f:  # 300 MB of holes: refused on its size, never read
        f.truncate(300_000_000)
    code, _, err = run_cli(capsys, "show", path)
    assert code == 2 and "the file is 300,000,000 bytes; at most 1,000,000" in err
