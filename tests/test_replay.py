"""Seeing a run: the Meshcat HTML replay, the animation, stop-when-reached, and the CLI's rough edges."""

import base64
import json
import math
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


# -- in space: the quadrotor's replay and the 3-D animation ---------------------------------------------

def _commands(html: str) -> list[dict]:
    """The scene's Meshcat commands inlined in a replay page, decoded (msgpack, base64 in data: URLs)."""
    msgpack = pytest.importorskip("msgpack")
    found = re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", html)
    out = []
    for c in found:
        try:
            out.append(msgpack.unpackb(base64.b64decode(c), raw=False, strict_map_key=False))
        except (ValueError, msgpack.ExtraData):  # the viewer's own blobs are not scene commands
            continue
    return [c for c in out if isinstance(c, dict) and "type" in c]


@pytest.fixture(scope="module")
def quadrotor_replayed(tmp_path_factory):
    """quadrotor_known for 12 s through the command line, with its replay and its animation (defaults)."""
    d = tmp_path_factory.mktemp("quadrotor")
    code = main(["run", "quadrotor_known", "--duration", "12", "--out", str(d / "run"), "--quiet",
                 "--html", str(d / "q.html"), "--animate", str(d / "q.gif")])
    assert code == 0
    return d


def test_quadrotor_replay_draws_its_airframe_posed_by_the_logged_attitude(quadrotor_replayed):
    from pydrake.common.eigen_geometry import Quaternion
    from pydrake.examples import QuadrotorPlant
    from pydrake.math import RollPitchYaw, RotationMatrix

    html = (quadrotor_replayed / "q.html").read_text()
    assert not re.findall(r"<(?:script|link|img)[^>]+(?:src|href)\s*=\s*[\"']https?://", html, flags=re.I)
    commands = _commands(html)
    objects = {c["path"]: c["object"] for c in commands if c["type"] == "set_object"}
    offsets = {c["path"]: np.array(c["matrix"][12:15]) for c in commands if c["type"] == "set_transform"}
    L = QuadrotorPlant().length()
    robot = "/drake/run/robot"
    for part in ("body", "arm_x", "arm_y", "rotor_0", "rotor_1", "rotor_2", "rotor_3", "nose"):
        assert f"{robot}/{part}" in objects, part
    assert all(g["type"] != "_meshfile_geometry" for o in objects.values() for g in o.get("geometries", ()))
    assert objects[f"{robot}/arm_x"]["geometries"][0]["width"] == pytest.approx(2 * L)  # the plant's arm, 0.15 m
    rotors = np.array([offsets[f"{robot}/rotor_{i}"][:2] for i in range(4)])
    assert np.allclose(rotors, [[L, 0], [0, L], [-L, 0], [0, -L]])  # the "+" of the plant's thrust moments
    for path in ("/drake/run/trail/segment_0", "/drake/run/p_hat", "/drake/run/source", "/drake/run/map/entry_4",
                 "/drake/run/world/wall", "/drake/run/world/obstacle_4"):
        assert path in objects, path

    animation = [c for c in commands if c["type"] == "set_animation"]
    assert len(animation) == 1
    clip = next(a["clip"] for a in animation[0]["animations"] if a["path"] == robot)
    tracks = {tr["name"]: {k["time"]: np.array(k["value"]) for k in tr["keys"]} for tr in clip["tracks"]}
    csv = np.genfromtxt(quadrotor_replayed / "run" / "trajectory.csv", delimiter=",", names=True)
    tilt = np.hypot(csv["roll"], csv["pitch"])
    assert tilt.max() > 0.1  # it banks: the check below compares real rotations
    checked = 0
    for frame, (x, y, z, w) in tracks[".quaternion"].items():
        row = int(np.argmin(np.abs(csv["t"] - frame / clip["fps"])))
        assert abs(csv["t"][row] - frame / clip["fps"]) < 1e-9
        logged = RollPitchYaw(csv["roll"][row], csv["pitch"][row], csv["yaw"][row]).ToRotationMatrix()
        drawn = RotationMatrix(Quaternion(w, x, y, z))
        angle = np.arccos(np.clip((np.trace(logged.matrix().T @ drawn.matrix()) - 1) / 2, -1, 1))
        assert angle < 1e-6, (frame, angle)
        assert np.allclose(tracks[".position"][frame], [csv["x"][row], csv["y"][row], csv["z"][row]], atol=1e-8)
        checked += tilt[row] > 0.1
    assert len(tracks[".quaternion"]) == 121 and checked > 5  # 12 s at 10 frames a second, some well banked


def test_space_run_animates_to_a_gif_of_the_default_frames(quadrotor_replayed):
    from navesc_drake.app.space_animation import FRAMES

    gif = Image.open(quadrotor_replayed / "q.gif")
    assert gif.n_frames == FRAMES and gif.size == (480, 448)
    first = np.asarray(gif.convert("RGB"), dtype=float)
    gif.seek(gif.n_frames - 1)
    last = np.asarray(gif.convert("RGB"), dtype=float)
    assert np.abs(first - last).mean() > 2.0  # the camera has turned, the paths have grown


def test_space_animation_draws_the_run_and_the_map_at_its_discovery():
    import matplotlib.pyplot as plt

    from navesc_drake.app.space_animation import TURN_DEG, SpaceAnimation

    r = simulate(load_scenario("particle_spheres_unknown"), 20.0)
    found = float(r.map_state.log[0]["time_s"])  # about 3.4 s
    scene = SpaceAnimation(r, frames=11)
    assert len(scene.samples) == 11 and scene.samples[-1] == len(r.t) - 1
    a = scene.artists
    seen = []
    for i in scene.samples:
        scene.draw(i)
        visible = sum(s.get_visible() for s in a["map"])
        seen.append(visible)
        assert visible == (len(r.final_map.obstacles) if r.t[i] >= found else 0)
    assert seen[0] == 0 and seen[-1] == len(r.final_map.obstacles) >= 1
    assert np.array_equal(np.array(a["p_hat"].get_data_3d()).T, r.p_hat)  # the whole path at the last frame
    assert np.array_equal(np.array(a["p_hat"].get_data_3d())[:, -1], r.p_hat[-1])
    assert np.array_equal(np.array(a["robot"].get_data_3d())[:, 0], r.q[-1])
    assert np.array_equal(np.array(a["source"].get_data_3d())[:, 0], r.source[-1])
    assert a["airframe"] == [] and "t =   20.0 s" in a["title"].get_text()
    scene.draw(scene.samples[0])
    azimuth0 = scene.ax.azim
    scene.draw(scene.samples[-1])
    assert scene.ax.azim - azimuth0 == pytest.approx(TURN_DEG)
    plt.close(scene.fig)


def test_space_animation_poses_the_quadrotors_airframe():
    import matplotlib.pyplot as plt
    from pydrake.examples import QuadrotorPlant
    from pydrake.math import RollPitchYaw

    from navesc_drake.app.space_animation import SpaceAnimation

    r = simulate(load_scenario("quadrotor_known"), 4.0)
    scene = SpaceAnimation(r, frames=5)
    L = QuadrotorPlant().length()
    i = int(np.argmax(np.hypot(r.attitude[:, 0], r.attitude[:, 1])))
    scene.draw(i)
    R = RollPitchYaw(r.attitude[i]).ToRotationMatrix().matrix()
    arm_x, arm_y, *rotors = (np.array(line.get_data_3d()).T for line in scene.artists["airframe"])
    assert np.allclose(arm_x, [r.q[i] - L * R[:, 0], r.q[i] + L * R[:, 0]])
    assert np.allclose(arm_y, [r.q[i] - L * R[:, 1], r.q[i] + L * R[:, 1]])
    assert np.allclose(rotors[0].mean(axis=0), r.q[i] + L * R[:, 0], atol=0.4 * L / 12 + 1e-9)
    assert np.allclose(np.linalg.norm(rotors[0] - (r.q[i] + L * R[:, 0]), axis=1), 0.4 * L)  # the rotor disc
    assert np.hypot(*r.attitude[i, :2]) > 0.05  # a banked pose: R is not the identity
    plt.close(scene.fig)


def test_unicycle_replay_and_animation_draw_it_about_its_axle_with_its_heading(tmp_path):
    """The TurtleBot's disc and heading bar posed by its logged pose: the axle, 0.08 m behind the sensor q
    (the csv's x, y), turned by the logged heading about the plane's normal."""
    code = main(["run", "turtlebot_known", "--duration", "15", "--out", str(tmp_path / "run"), "--quiet",
                 "--html", str(tmp_path / "u.html"), "--animate", str(tmp_path / "u.gif")])
    assert code == 0 and Image.open(tmp_path / "u.gif").n_frames > 10
    commands = _commands((tmp_path / "u.html").read_text())
    objects = {c["path"] for c in commands if c["type"] == "set_object"}
    robot = "/drake/run/robot"
    assert {f"{robot}/body", f"{robot}/heading"} <= objects
    clip = next(a["clip"] for c in commands if c["type"] == "set_animation" for a in c["animations"]
                if a["path"] == robot)
    tracks = {tr["name"]: {k["time"]: np.array(k["value"]) for k in tr["keys"]} for tr in clip["tracks"]}
    csv = np.genfromtxt(tmp_path / "run" / "trajectory.csv", delimiter=",", names=True)
    assert np.ptp(csv["heading"]) > 1.0  # it turns: the check below compares real headings
    for frame, position in tracks[".position"].items():
        row = int(np.argmin(np.abs(csv["t"] - frame / clip["fps"])))
        h = csv["heading"][row]
        axle = (csv["x"][row] - 0.08 * np.cos(h), csv["y"][row] - 0.08 * np.sin(h))
        assert np.allclose(position, [axle[0], 0.0, axle[1]], atol=1e-8)
        x, y, z, w = tracks[".quaternion"][frame]
        assert abs(2 * np.arctan2(-y, w) - h) % (2 * np.pi) == pytest.approx(0.0, abs=1e-6) or \
            abs(abs(2 * np.arctan2(-y, w) - h) % (2 * np.pi) - 2 * np.pi) < 1e-6


def test_turn_rate_replay_turns_the_unicycle_and_its_front_wedge_by_the_logged_heading(tmp_path):
    """turtlebot_ring's page: the robot's frames turned by the csv's heading (within 1e-6 rad), its front
    wedge's tip along that heading, and the predicted ring (the summary's) about the source."""
    from pydrake.common.eigen_geometry import Quaternion
    from pydrake.math import RotationMatrix

    code = main(["run", "turtlebot_ring", "--duration", "200", "--out", str(tmp_path / "run"), "--quiet",
                 "--html", str(tmp_path / "r.html")])
    assert code == 0
    commands = _commands((tmp_path / "r.html").read_text())
    objects = {c["path"]: c["object"] for c in commands if c["type"] == "set_object"}
    vertices = lambda path: np.frombuffer(  # noqa: E731
        objects[path]["geometries"][0]["data"]["attributes"]["position"]["array"].data, "<f4").reshape(-1, 3)
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    ring = vertices("/drake/run/source/ring")
    assert np.allclose(np.hypot(ring[:, 0], ring[:, 2]), summary["ring"]["predicted_radius_m"], rtol=1e-6)
    tip = vertices("/drake/run/robot/front")[0].astype(float)  # in the robot's frame: x ahead
    assert tip[0] == pytest.approx(0.105, rel=1e-6) and tip[2] == 0.0  # at the disc's front
    clip = next(a["clip"] for c in commands if c["type"] == "set_animation" for a in c["animations"]
                if a["path"] == "/drake/run/robot")
    tracks = {tr["name"]: {k["time"]: np.array(k["value"]) for k in tr["keys"]} for tr in clip["tracks"]}
    csv = np.genfromtxt(tmp_path / "run" / "trajectory.csv", delimiter=",", names=True)
    assert np.ptp(csv["heading"]) > 2 * np.pi  # it turns round: the check compares every heading
    for frame, (x, y, z, w) in tracks[".quaternion"].items():
        row = int(np.argmin(np.abs(csv["t"] - frame / clip["fps"])))
        h = csv["heading"][row]
        R = RotationMatrix(Quaternion(w, x, y, z)).matrix()
        drawn = math.atan2(R[2, 0], R[0, 0])  # the body's x (ahead) in the plane (world x, world z)
        assert abs(math.remainder(drawn - h, 2 * math.pi)) < 1e-6, (frame, drawn, h)
        ahead = R @ tip
        assert abs(math.remainder(math.atan2(ahead[2], ahead[0]) - h, 2 * math.pi)) < 1e-6  # the wedge points ahead
    assert len(tracks[".quaternion"]) == 2001  # 200 s at 10 frames a second
