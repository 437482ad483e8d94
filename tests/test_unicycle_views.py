"""The unicycle seen: the summary's ring for a loop that converges to one (!TurnRate), predicted against
measured, only for such loops; the heading triangles and the predicted ring in the figures."""

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.collections  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from scipy.special import j0  # noqa: E402

from navesc_drake import load_scenario, simulate  # noqa: E402
from navesc_drake.app.plotting import draw_ring, heading_wedges, plot_trajectory  # noqa: E402
from navesc_drake.config.esc import TurnRate  # noqa: E402
from navesc_drake.sim.ring import RING_TOLERANCE, has_ring, predicted_ring  # noqa: E402

SCENARIOS = sorted(p.stem for p in (Path(__file__).parents[1] / "navesc_drake" / "config" / "scenarios").glob("*.yaml"))


def test_heading_wedges_point_along_the_heading():
    poses = np.array([[1.0, 2.0, 0.0], [0.0, 0.0, 2.0], [-1.0, 0.5, -2.5]])
    w = heading_wedges(poses, 0.3)
    for (x, y, th), tri in zip(poses, w):
        assert np.allclose(tri[0], [x + 0.3 * math.cos(th), y + 0.3 * math.sin(th)], atol=1e-12)  # the tip
        assert np.allclose((tri[1] + tri[2]) / 2, [x, y], atol=1e-12)  # the base through the pose
        assert np.linalg.norm(tri[1] - tri[2]) == pytest.approx(0.24)  # 0.8 size wide, across the heading
        assert np.dot(tri[1] - tri[2], [math.cos(th), math.sin(th)]) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("name", SCENARIOS)
def test_only_the_turn_rate_loops_have_a_ring(name):
    sc = load_scenario(name)
    assert has_ring(sc) == isinstance(sc.esc.loop, TurnRate)


def test_the_predicted_ring_is_the_averaged_closed_form():
    """rho*^2 = V J0(a |G_tau|) / (-kappa H), kappa = C a R_eff / 2, R_eff = Re[(s - j V / w) G_tau G_h],
    here for the raw field f0 = q |x - x*|^2 (H = 2 q), written out again."""
    sc = load_scenario("turtlebot_ring")
    e, loop, robot = sc.esc, sc.esc.loop, sc.robot
    H = 2.0 * sc.make_source_field().q[0]
    g_tau = 1.0 / (1.0 + 1j * e.omega * robot.time_constant)
    g_h = 1j * e.omega / (1j * e.omega + e.h)
    r_eff = ((robot.sensor_offset - 1j * loop.speed / e.omega) * g_tau * g_h).real
    kappa = e.C * loop.amplitude * r_eff / 2.0
    rho = math.sqrt(loop.speed * j0(loop.amplitude * abs(g_tau)) / (-kappa * H))
    assert predicted_ring(sc) == pytest.approx(rho, rel=1e-12)
    assert 0.25 < rho < 0.3  # the averaged ring of docs/theory/unicycle.md, 0.282 m


def test_draw_ring_is_a_circle_of_the_predicted_radius_about_the_source():
    class Fake:
        summary = {"ring": {"predicted_radius_m": 0.3}}
        source = np.array([[1.0, -2.0], [1.5, -2.0]])

    fig, ax = plt.subplots()
    line = draw_ring(ax, Fake(), 1)
    xy = np.column_stack(line.get_data())
    assert np.allclose(np.hypot(xy[:, 0] - 1.5, xy[:, 1] + 2.0), 0.3, atol=1e-12)
    Fake.summary = {}
    assert draw_ring(ax, Fake()) is None  # a loop without a ring: nothing drawn
    plt.close(fig)


@pytest.fixture(scope="module")
def ring_run():
    return simulate(load_scenario("turtlebot_ring"))


@pytest.mark.slow
def test_the_summary_states_the_ring_predicted_and_measured(ring_run):
    r = ring_run
    ring = r.summary["ring"]
    assert ring["predicted_radius_m"] == pytest.approx(predicted_ring(r.scenario), rel=1e-12)
    keep = r.t >= 0.8 * r.t[-1]  # the last 20 % (from t = 0)
    dist = np.hypot(*(r.pose[keep, :2] - r.source[keep]).T)  # the axle's distance to the source
    assert ring["measured_radius_m"] == pytest.approx(dist.mean(), rel=1e-12)
    assert ring["spread_m"] == pytest.approx(np.ptp(dist), rel=1e-12)
    assert ring["window_s"] == pytest.approx([160.0, 200.0])
    assert abs(ring["measured_radius_m"] / ring["predicted_radius_m"] - 1.0) < 0.03  # measured: 0.7 %
    assert ring["spread_m"] < 0.05 * ring["predicted_radius_m"]  # on the ring, not passing through it
    assert ring["on_ring"] and r.summary["reached"] and ring["tolerance_rel"] == RING_TOLERANCE
    off = np.abs(np.hypot(*(r.pose[:, :2] - r.source).T) / ring["predicted_radius_m"] - 1.0)
    assert ring["max_off_ring_rel"] == pytest.approx(off[keep].max(), rel=1e-12)
    t_ring = r.summary["time_to_reach_s"]
    assert t_ring == ring["time_to_ring_s"] and 100.0 < t_ring < 160.0  # measured: 141.4 s
    assert off[r.t >= t_ring].max() <= RING_TOLERANCE < off[r.t < t_ring][-1]  # on it from then, not before


@pytest.mark.slow
def test_a_loop_without_a_ring_keeps_its_summary():
    r = simulate(load_scenario("turtlebot_known"), 30.0)
    assert "ring" not in r.summary
    assert r.summary["reached"] == (r.summary["final_error_m"] <= r.summary["goal_tolerance_m"])


@pytest.mark.slow
def test_the_trajectory_figure_draws_the_headings_and_the_ring(ring_run, tmp_path):
    r = ring_run
    fig = plot_trajectory(r, tmp_path / "t.png")
    ax = fig.axes[0]
    every = max(1, int(round(4.0 / r.scenario.log_period)))
    wedges = [c for c in ax.collections if isinstance(c, matplotlib.collections.PolyCollection)
              and len(c.get_paths()) == len(r.pose[::every])]
    assert wedges, "no heading triangles at the footprints' poses"
    tips = np.array([p.vertices[0] for p in wedges[0].get_paths()])
    x, y, th = r.pose[::every].T
    ahead = (tips - np.column_stack([x, y])) / np.hypot(*(tips - np.column_stack([x, y])).T)[:, None]
    assert np.allclose(ahead, np.column_stack([np.cos(th), np.sin(th)]), atol=1e-9)
    ring = [ln for a in [ax, *ax.child_axes] for ln in a.get_lines() if ln.get_label().startswith("predicted ring")]
    assert len(ring) == 2  # the figure's and its zoom's
    xy = np.column_stack(ring[0].get_data())
    assert np.allclose(np.hypot(*(xy - r.source[-1]).T), r.summary["ring"]["predicted_radius_m"], atol=1e-12)
    assert (tmp_path / "t.png").stat().st_size > 10_000
    plt.close(fig)


@pytest.mark.slow
def test_a_ring_run_cut_short_has_not_reached():
    r = simulate(load_scenario("turtlebot_ring"), 60.0)  # still on its way in at 60 s (on the ring from 141 s)
    ring = r.summary["ring"]
    assert not ring["on_ring"] and not r.summary["reached"] and ring["max_off_ring_rel"] > RING_TOLERANCE
    assert r.summary["time_to_reach_s"] is None
