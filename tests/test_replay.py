"""Seeing a run: the Meshcat HTML replay, the animation, stop-when-reached, and the CLI's rough edges."""

import base64
import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from navesc_drake import load_scenario, simulate
from navesc_drake.app.cli import main

pytestmark = pytest.mark.slow  # the whole module: a run of the full suite, not the fast tier


@pytest.fixture(scope="module")
def replayed(tmp_path_factory):
    d = tmp_path_factory.mktemp("replay")
    code = main(["run", "particle_static", "--duration", "40", "--out", str(d / "run"), "--quiet",
                 "--html", str(d / "out.html"), "--animate", str(d / "out.gif")])
    assert code == 0
    return d


def test_html_replay_is_one_offline_page_with_the_recording(replayed):
    html = (replayed / "out.html").read_text()
    assert html.lstrip().lower().startswith("<!doctype html") or "<html" in html[:2000].lower()
    assert 1e6 < len(html) < 8e6  # the inlined viewer (about 2.3 MB) and the recording
    # nothing is loaded from elsewhere: no script, stylesheet or image from a URL, and the scene's commands
    # are fetched from data: URLs inside the page
    assert not re.findall(r"<(?:script|link|img)[^>]+(?:src|href)\s*=\s*[\"']https?://", html, flags=re.I)
    fetched = re.findall(r'fetch\("([^"]{0,40})', html)
    assert fetched and all(f.startswith("data:application/") for f in fetched)  # the viewer's wasm, the scene
    commands = [base64.b64decode(c) for c in re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", html)]
    scene = b"".join(commands)
    for path in (b"/robot", b"/p_hat", b"/source", b"trail/segment_0", b"map/entry_0_0", b"world/wall", b"world/obstacle_4"):
        assert path in scene, path
    animation = [c for c in commands if b"set_animation" in c]
    assert len(animation) == 1 and b"/robot" in animation[0] and b"visible" in animation[0]


def test_animation_has_enough_frames_of_the_run(replayed):
    gif = Image.open(replayed / "out.gif")
    assert gif.n_frames >= 50
    first = np.asarray(gif.convert("RGB"), dtype=float)
    gif.seek(gif.n_frames - 1)
    last = np.asarray(gif.convert("RGB"), dtype=float)
    assert first.shape == last.shape and np.abs(first - last).mean() > 0.5  # the picture changes


def test_output_folders_have_the_usual_permissions(replayed):
    umask = os.umask(0)
    os.umask(umask)
    assert (replayed / "run").stat().st_mode & 0o777 == 0o777 & ~umask


def test_mp4_without_ffmpeg_is_one_clear_line(tmp_path, capsys, monkeypatch):
    import navesc_drake.app.animation as animation

    monkeypatch.setattr(animation, "ffmpeg_path", lambda: None)
    code = main(["run", "particle_static", "--duration", "1", "--out", str(tmp_path / "o"), "--animate",
                 str(tmp_path / "a.mp4")])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "needs ffmpeg" in err[0]
    assert not (tmp_path / "o").exists() and not (tmp_path / "a.mp4").exists()


def test_stop_when_reached_ends_soon_after_reaching():
    sc = load_scenario("particle_static")
    full = simulate(sc).summary
    sc.stop_when_reached = True
    r = simulate(sc)
    s = r.summary
    assert s["reached"] and s["stopped_when_reached_s"] is not None
    assert r.t[-1] == pytest.approx(s["stopped_when_reached_s"], abs=1e-9)
    assert s["stopped_when_reached_s"] - full["time_to_reach_s"] <= 10.0
    assert s["stopped_when_reached_s"] - s["time_to_reach_s"] >= sc.reach_hold_s - 1e-9
    assert abs(s["time_to_reach_s"] - full["time_to_reach_s"]) < 0.5
    assert full["stopped_when_reached_s"] is None


def test_stop_when_reached_on_the_modular_path_too():
    sc = load_scenario("particle_static")
    sc.stop_when_reached = True
    s = simulate(sc, implementation="modular").summary
    assert s["reached"] and s["stopped_when_reached_s"] < 90.0


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "navesc_drake", *args], capture_output=True, text=True)


def test_help_lists_every_command_and_version():
    p = _cli("--help")
    assert p.returncode == 0
    for command in ("list", "show", "run", "linearize", "diagram", "sweep", "bench"):
        assert command in p.stdout
    assert "``" not in p.stdout
    v = _cli("--version")
    assert v.returncode == 0 and re.match(r"navesc \d+\.\d+", v.stdout)


def test_run_line_shows_small_errors_and_a_collision_time(tmp_path):
    p = _cli("run", "particle_static", "--duration", "150", "--out", str(tmp_path / "a"), "--quiet")
    assert re.search(r"final_error=0\.3\d\d mm", p.stdout), p.stdout
    c = _cli("run", "particle_collision", "--out", str(tmp_path / "b"), "--quiet")
    assert c.returncode == 0 and re.search(r"collided at t = 0\.0091\d* s", c.stdout), c.stdout
    summary = json.loads((tmp_path / "b" / "summary.json").read_text())
    assert summary["status"] == "collided"


def test_theorem_note_for_a_scenario_that_breaks_it_on_purpose(tmp_path):
    p = _cli("run", "mecanum_known", "--duration", "1", "--out", str(tmp_path / "m"), "--quiet")
    lines = [line for line in p.stderr.splitlines() if line.startswith("navesc:")]
    assert lines == [l for l in lines if ": note: " in l] and len(lines) == 1, p.stderr
    mine = tmp_path / "mine.yaml"
    mine.write_text("esc: {C: -30}\n")
    q = _cli("run", str(mine), "--duration", "1", "--out", str(tmp_path / "x"), "--quiet")
    assert "warning" in q.stderr and "|C| = 30 is not << h = 20" in q.stderr


def test_diagram_prints_no_fontconfig_warning(tmp_path):
    p = _cli("diagram", "particle_static", "--out", str(tmp_path / "d.svg"))
    assert p.returncode == 0 and "Fontconfig" not in p.stderr
    assert (tmp_path / "d.svg").stat().st_size > 5000


def test_progress_off_a_terminal_is_one_final_line(tmp_path):
    p = _cli("run", "particle_static", "--duration", "5", "--out", str(tmp_path / "p"))
    progress = [line for line in p.stderr.splitlines() if "simulated time" in line]
    assert len(progress) == 1 and "5/5 s" in progress[0]
