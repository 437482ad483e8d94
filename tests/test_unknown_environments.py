"""Unknown environments: the online map, discovery by proximity and lidar, k policies, bumpless updates."""

import dataclasses
import json
import math

import numpy as np
import pytest

from navesc_drake import load_scenario, simulate
from navesc_drake.model.k_policy import adaptive_k, local_minima
from navesc_drake.model.navigation import ObstacleMap
from navesc_drake.model.source_field import SourceField
from navesc_drake.model.disc import DiscObstacle, DiscWorkspace


@pytest.fixture(scope="module")
def unknown_run():
    return simulate(load_scenario("particle_unknown"))


def test_particle_unknown_reaches_the_source_collision_free(unknown_run):
    s = unknown_run.summary
    assert s["reached"] and s["final_error_m"] < 0.05 and s["time_to_reach_s"] < 150
    assert not s["collided"] and s["min_clearance_m"] > 0
    log = s["map"]["discoveries"]
    assert len(log) >= 3
    times = [r["time_s"] for r in log]
    assert times == sorted(times)  # logged in order
    assert [r["k_after"] for r in log] == [float(i + 1) for i in range(len(log))]  # the +1 rule from k = 0
    assert s["map"]["k"] == float(len(log))
    assert len(set(r["obstacle"] for r in log)) == len(log)  # each obstacle once
    assert s["run"]["implementation"] == "fast"  # the compiled loop, the map in its parameters


def test_proximity_discovery_is_at_the_crossing_time(unknown_run):
    """The witness isolates the moment the robot comes within range: at the logged event the distance to
    the boundary equals the range to < 1e-6 m x the approach speed, i.e. the time is within 1e-6 s."""
    world = unknown_run.scenario.make_world()
    rng = unknown_run.scenario.detection.range
    t, q = unknown_run.t, unknown_run.q
    for r in unknown_run.summary["map"]["discoveries"]:
        o = world.obstacles[r["obstacle"]]
        w_event = o.signed_distance(*r["q"]) - rng
        # approach rate of the witness from the logged samples just before the event
        i = np.searchsorted(t, r["time_s"]) - 1
        w = o.signed_distance(q[i - 1 : i + 1, 0], q[i - 1 : i + 1, 1]) - rng
        rate = (w[1] - w[0]) / (t[i] - t[i - 1])
        assert rate < 0 and w[1] > 0  # approaching, still outside range at the last sample
        assert abs(w_event / rate) < 1e-6  # the event time is within 1e-6 s of the crossing
        assert (r["time_s"] / unknown_run.scenario.log_period) % 1 > 1e-6  # not on a sample


def test_adaptive_k_for_the_inner_omni_obstacles():
    """The bundled omni world, its three inner obstacles inflated by 0.2 m: k = 3 (the +1 rule after three
    discoveries) leaves a spurious minimum near (0.47, +-1.0); the adaptive policy picks k = 4."""
    ws = DiscWorkspace((1.5, 0.0), 2.2)
    obs = tuple(DiscObstacle(c, 0.13 + 0.2) for c in [(1.0, 0.0), (1.5, 1.0), (1.5, -1.0)])
    field = SourceField((1.0, 1.0), (2.0, 0.0))
    minima = local_minima(ObstacleMap(ws, obs, 3.0), field)
    assert any(np.hypot(x - 0.47, abs(y) - 1.0) < 0.05 for x, y in minima), minima
    assert local_minima(ObstacleMap(ws, obs, 4.0), field) == []
    assert adaptive_k(ObstacleMap(ws, obs, 3.0), field, 3.0) == 4.0


@pytest.mark.parametrize("measurement", ["plume", "margin"])
def test_the_goal_of_a_transform_off_the_source_is_not_a_spurious_minimum(measurement):
    """phi = 0 where f0 = 0, which need not be at the source: a plume's peak lies s* downwind of it (9 mm
    here), and an RSSI transform whose p0 is taken too low is 0 on a disc about it. local_minima ends there, and must
    not count it: once it did, the adaptive policy climbed to k_max on every plume map and flattened phi."""
    from navesc_drake.model.source_fields import LogDistanceField, PlumeField

    ws = DiscWorkspace((0.0, 0.0), 3.0)
    obs = (DiscObstacle((1.2, 0.4), 0.25),)
    if measurement == "plume":
        m = PlumeField(1.0, 0.5, (0.88, 0.47), 0.1, 1e-6, 1.0, 1e-6)
        zero = np.array(m.direction) * m.peak_offset
        assert 5e-3 < m.peak_offset < 2e-2
    else:  # the agent takes p0 3 dB too low: f0 = 0 on the disc 20 log10(1 + r^2 / d0^2) <= 3 dB, r <= 6.4 cm
        m = LogDistanceField(-40.0, 2.0, 0.1, -43.0, 2.0, 0.1, None)
        zero = np.array([0.04, 0.03])
    field = SourceField(m.weights_for(2), (0.0, 0.0), measurement=m)
    assert field.f0(*zero) == pytest.approx(0.0, abs=1e-9) and np.hypot(*zero) > 1e-3
    assert local_minima(ObstacleMap(ws, obs, 2.0), field) == []
    assert adaptive_k(ObstacleMap(ws, obs, 0.0), field, 0.0) == 2.0  # n + 1, not k_max


@pytest.mark.slow
def test_a_shadowed_fields_own_minima_do_not_raise_k():
    """8 dB of shadowing at 0.5 m gives f0 minima of its own; with one obstacle on the map phi has them too,
    and they are the field's (phi without the obstacle has each within 0.3 m), so the adaptive policy stops at
    n + 1 = 2 instead of climbing to k_max. The omni world's spurious minimum (an obstacle's) still counts."""
    from navesc_drake.model.k_policy import field_minima
    from navesc_drake.model.source_fields import LogDistanceField, Shadowing

    ws = DiscWorkspace((0.0, 0.0), 3.0)
    obs = (DiscObstacle((1.2, 0.4), 0.25),)
    m = LogDistanceField(-40.0, 2.0, 0.1, -40.0, 2.0, 0.1, Shadowing.draw(8.0, 0.5, 4, 2))
    field = SourceField(m.weights_for(2), (0.0, 0.0), measurement=m)
    minima = local_minima(ObstacleMap(ws, obs, 2.0), field)
    assert len(minima) >= 3
    assert field_minima(ObstacleMap(ws, obs, 2.0), field, minima).all()
    assert adaptive_k(ObstacleMap(ws, obs, 0.0), field, 0.0) == 2.0
    omni_ws = DiscWorkspace((1.5, 0.0), 2.2)
    omni = tuple(DiscObstacle(c, 0.13 + 0.2) for c in [(1.0, 0.0), (1.5, 1.0), (1.5, -1.0)])
    quadratic = SourceField((1.0, 1.0), (2.0, 0.0))
    spurious = local_minima(ObstacleMap(omni_ws, omni, 3.0), quadratic)
    assert spurious and not field_minima(ObstacleMap(omni_ws, omni, 3.0), quadratic, spurious).any()


def _scaled_world(q: float):
    """Five discs in the particle's 3 m workspace, the source at the origin, f0 = q |p|^2."""
    ws = DiscWorkspace((0.0, 0.0), 3.0)
    obs = tuple(DiscObstacle(c, 0.25) for c in [(1.2, 0.4), (-1.0, 1.3), (0.3, -1.5), (-1.6, -0.8), (1.5, 1.6)])
    return ws, obs, SourceField((q, q), (0.0, 0.0))


@pytest.mark.parametrize("shape", ["disc", "ellipse", "sphere", "ellipsoid"])
def test_offset_points_lie_at_the_distance_outside_the_shape(shape):
    """offset_points uses beta and grad beta alone; each point is at the stated distance from the shape."""
    from navesc_drake.model.ellipse import EllipseObstacle
    from navesc_drake.model.ellipsoid import EllipsoidObstacle
    from navesc_drake.model.shapes import offset_points

    o = {"disc": DiscObstacle((0.4, -0.2), 0.3), "ellipse": EllipseObstacle((0.4, -0.2), (0.5, 0.15), 0.7),
         "sphere": DiscObstacle((0.4, -0.2, 1.0), 0.3),
         "ellipsoid": EllipsoidObstacle((0.4, -0.2, 1.0), (0.5, 0.3, 0.15), (0.3, -0.4, 1.1))}[shape]
    for d in (1e-3, 0.05):
        q = offset_points(o, d, 64)
        np.testing.assert_allclose(o.signed_distance(*q.T), d, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("n", [2, 3])
def test_a_thin_shapes_least_gap_is_found_at_its_tips(n):
    """The rays are even in the shape's frame and include its axes: on an ellipse of aspect 20 (an ellipsoid
    of 16) the least 1 - phi from the default rays is the one from 100 times as many. Rays even in angle
    miss the tips, where |grad beta| and with it the gap is least: 64 of them read a gap 52 times too large."""
    from navesc_drake.model.ellipse import EllipseObstacle
    from navesc_drake.model.ellipsoid import EllipsoidObstacle
    from navesc_drake.model.k_policy import BARRIER_RAYS, barrier_gap
    from navesc_drake.model.navigation import phi_gap
    from navesc_drake.model.shapes import offset_points

    o = (EllipseObstacle((1.0, 0.5), (1.0, 0.05), 0.4) if n == 2
         else EllipsoidObstacle((1.0, 0.5, 0.2), (0.8, 0.1, 0.05), (0.3, -0.2, 0.5)))
    m = ObstacleMap(DiscWorkspace((0.0,) * n, 3.0), (o,), 5.0)
    field = SourceField((16.0,) * n, (0.0,) * n)
    q = offset_points(o, 3e-3, 100 * BARRIER_RAYS[n])
    dense = phi_gap(m, field.f0(*q.T), *q.T).min()
    assert barrier_gap(m, field) == pytest.approx(dense, rel=1e-6)


def test_the_barrier_gap_is_one_minus_phi_in_50_digits():
    """barrier_gap against 1 - f0 / (f0^k + beta)^(1/k) in 50-digit decimals at the same points, for gaps
    down to 1e-15, where 1 - phi in floats has no digit left."""
    from decimal import Decimal, getcontext

    from navesc_drake.model.k_policy import BARRIER_DISTANCE, barrier_gap
    from navesc_drake.model.shapes import offset_points

    getcontext().prec = 50
    ws, obs, field = _scaled_world(16.0)
    for k in (2.0, 5.0, 8.0):
        m = ObstacleMap(ws, obs, k)
        exact = []
        for o in obs:
            for q in offset_points(o, BARRIER_DISTANCE * ws.radius, 64):
                beta = Decimal(1)
                for sh in m.shapes():
                    beta *= Decimal(float(sh.beta(*q)))
                f0 = Decimal(float(field.f0(*q)))
                exact.append(1 - f0 / (f0 ** int(k) + beta) ** (Decimal(1) / Decimal(int(k))))
        assert barrier_gap(m, field) == pytest.approx(float(min(exact)), rel=1e-9)


def test_adaptive_k_stops_short_of_losing_the_barrier():
    """f0 = 16 |p|^2 (a transform that scales f0 up, as a shadowing margin does): 1 - phi 3 mm outside the
    discs falls by about f0 ~ 100 per unit of k, to 3.3e-12 at k = 6 = n + 1. The policy stops at k = 5, the
    largest k whose gap is at least 1e-11; without that limit it takes 6."""
    from navesc_drake.model.k_policy import BARRIER_GAP, Adaptive, barrier_gap

    ws, obs, field = _scaled_world(16.0)
    gaps = {k: barrier_gap(ObstacleMap(ws, obs, float(k)), field) for k in range(1, 8)}
    assert all(gaps[k + 1] < gaps[k] / 10 for k in range(1, 7))
    assert gaps[5] >= BARRIER_GAP > gaps[6]
    assert adaptive_k(ObstacleMap(ws, obs, 0.0), field, 0.0) == 5.0
    assert adaptive_k(ObstacleMap(ws, obs, 0.0), field, 0.0, least_gap=0.0) == 6.0
    assert Adaptive().next_k(ObstacleMap(ws, obs, 0.0), field) == 5.0  # the policy passes its barrier_gap
    assert Adaptive(barrier_gap=0.0).next_k(ObstacleMap(ws, obs, 0.0), field) == 6.0
    # a k that the new map has taken the barrier from comes down to 5; one that keeps it (5.5: 3.5e-11) stays
    assert adaptive_k(ObstacleMap(ws, obs, 7.0), field, 7.0) == 5.0
    assert adaptive_k(ObstacleMap(ws, obs, 5.5), field, 5.5) == 5.5
    assert adaptive_k(ObstacleMap(ws, obs, 7.0), field, 7.0, least_gap=0.0) == 7.0
    _, _, unit = _scaled_world(1.0)  # f0 = |p|^2: the gap at n + 1 is 5.5e-5, and the limit does not bind
    assert barrier_gap(ObstacleMap(ws, obs, 6.0), unit) > 1e-5
    assert adaptive_k(ObstacleMap(ws, obs, 0.0), unit, 0.0) == 6.0


@pytest.mark.slow
def test_the_shadowed_world_that_crashed_keeps_its_barrier():
    """shadowing_worlds, 4 dB at 0.5 m, world 17: the 3-sigma margin scales f0 up about 16 times, and with k
    raised to 8 at the second discovery 1 - phi 3 mm from the disc was 9e-16; the agent drove into it at 7.7 s.
    With k held where the barrier is readable (5) the run is collision-free."""
    from navesc_drake.config.sweep_spec import load_sweep
    from navesc_drake.model.k_policy import BARRIER_GAP, barrier_gap

    sweep = load_sweep("shadowing_worlds")
    point = next(p for p in sweep.points if p["shadowing_db"] == 4.0 and p["correlation_m"] == 0.5)
    sc = sweep.scenario(point, 17)
    r = simulate(sc)
    log = r.summary["map"]["discoveries"]
    assert len(log) >= 2 and not r.summary["collided"]
    assert r.summary["min_clearance_m"] > 0.01
    assert barrier_gap(r.final_map, sc.make_source_field()) >= BARRIER_GAP
    assert barrier_gap(dataclasses.replace(r.final_map, k=8.0), sc.make_source_field()) < 1e-13


def test_the_plus_one_rule_with_the_reset_settles_where_the_check_finds_a_spurious_minimum():
    """With the filter reset on, particle_unknown's +1 rule leaves k = 2 after two discoveries, and the ESC
    settles at the spurious minimum that local_minima finds for that map."""
    sc = load_scenario("particle_unknown")
    sc.navigation.bumpless = True
    r = simulate(sc, duration=60.0)
    log = r.summary["map"]["discoveries"]
    assert [e["k_after"] for e in log] == [1.0, 2.0]
    minima = local_minima(r.final_map, sc.make_source_field())
    assert len(minima) == 1
    assert np.hypot(*(r.p_hat[-1] - minima[0])) < 0.15
    assert not r.summary["reached"]


def test_the_filter_reset_removes_the_transient():
    """At a discovery phi steps at the robot. With the reset off, the high-pass filter passes the step:
    e jumps by about the step of phi. With it on, e does not jump."""
    def first_discovery(bumpless, C=-50.0):
        sc = load_scenario("particle_unknown")
        sc.navigation.bumpless = bumpless
        sc.esc.C = C
        return simulate(sc, duration=2.5)

    on, off = first_discovery(True), first_discovery(False)
    t_d = off.summary["map"]["discoveries"][0]["time_s"]
    assert on.summary["map"]["discoveries"][0]["time_s"] == pytest.approx(t_d, abs=1e-9)
    i = np.searchsorted(off.t, t_d)
    jump_phi = off.phi[i] - off.phi[i - 1]
    assert jump_phi > 0.05  # the map update steps phi up
    assert off.e[i] - off.e[i - 1] == pytest.approx(jump_phi, rel=0.2)
    assert abs(on.e[i] - on.e[i - 1]) < 0.2 * jump_phi


def test_without_the_reset_a_large_gain_throws_the_robot_out():
    """C = -100: with the reset the particle stays inside; without, the step at the first discovery throws
    it into the wall, and the run stops there with finite values."""
    def run(bumpless):
        sc = load_scenario("particle_unknown")
        sc.navigation.bumpless = bumpless
        sc.esc.C = -100.0
        return simulate(sc, duration=5.0)

    on, off = run(True), run(False)
    assert on.summary["status"] == "completed" and not on.summary["collided"]
    assert off.summary["status"] == "left_workspace" and off.summary["collided"]
    assert off.summary["stop_time_s"] < 5.0
    assert np.all(np.isfinite(off.q)) and np.all(np.isfinite(off.phi))
    assert abs(np.hypot(*off.q[-1]) - 3.0) < 1e-6  # it stopped on the wall


@pytest.mark.parametrize("shape", ["disc", "ellipse"])
def test_lidar_estimates_noise_free(shape):
    """Scans from a few poses around each obstacle, placed by the map rule: one cluster per obstacle, its
    accepted fit within 1e-6 m of the true shape (noise-free hits lie on it)."""
    from navesc_drake.model.lidar import cast
    from navesc_drake.model.lidar_map import HitClusters, LidarMapRule

    name = "particle_lidar" if shape == "disc" else "particle_lidar_ellipses"
    world = load_scenario(name).make_world()
    rule = LidarMapRule(180, 1.5, fit="circle" if shape == "disc" else "ellipse")
    clusters = HitClusters()
    for o in world.obstacles:
        for ang in np.linspace(0, 2 * np.pi, 5, endpoint=False):
            pose = np.array(o.center) + 0.7 * np.array([np.cos(ang), np.sin(ang)])
            if world.clearance(*pose) > 0.05:
                clusters, _ = rule.update(clusters, cast(world, pose, 180, 1.5))
    assert len(clusters.clusters) == len(world.obstacles)
    for c in clusters.clusters:
        est = c.fit
        true = min(world.obstacles, key=lambda o: np.hypot(*(np.array(o.center) - est.center)))
        assert type(est) is type(true)
        assert np.hypot(*(np.array(est.center) - true.center)) < 1e-6
        if shape == "disc":
            assert abs(est.radius - true.radius) < 1e-6
        else:
            assert np.abs(np.sort(est.semi_axes) - np.sort(true.semi_axes)).max() < 1e-6
            pts = est.outline(90)  # the same ellipse: boundary points of the estimate lie on the true one
            assert np.abs(true.signed_distance(pts[:, 0], pts[:, 1])).max() < 1e-6


@pytest.mark.slow
def test_lidar_run_maps_every_obstacle_and_reaches(tmp_path, capsys):
    """particle_lidar through `navesc run`: the final map has each obstacle once, within 2 cm (after the
    5 cm inflation is taken off), and the summary and the discovery figure are written."""
    from navesc_drake.app.cli import main

    out = tmp_path / "lidar"
    assert main(["run", "particle_lidar", "--out", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["reached"] and not s["collided"]
    world = load_scenario("particle_lidar").make_world()
    mapped = s["map"]["obstacles"]
    assert len(mapped) == len(world.obstacles) == len(set(s["map"]["discovered_obstacles"]))
    for m in mapped:
        true = min(world.obstacles, key=lambda o: np.hypot(*(np.array(o.center) - m["center"])))
        assert np.hypot(*(np.array(m["center"]) - true.center)) < 0.02
        assert abs(m["radius"] - 0.05 - true.radius) < 0.02
    assert s["map"]["k"] >= 4
    assert (out / "discoveries.png").stat().st_size > 20000


@pytest.mark.parametrize("w", [None, 0.1, 2.5])
def test_unknown_world_rule_phi0(w):
    """k = 0: phi_0 = w f0 / (w f0 + beta_0) (w = 1 by default, the paper's 0.1), and its closed-form
    gradient."""
    from navesc_drake.model.navigation import grad_phi_at, phi_at

    ws = DiscWorkspace((0.0, 0.0), 3.0)
    m = ObstacleMap(ws, (), 0.0) if w is None else ObstacleMap(ws, (), 0.0, k0_weight=w)
    w = 1.0 if w is None else w
    f = SourceField((1.0, 2.0), (0.3, -0.2))
    x, y = 0.7, 1.1
    f0 = (x - 0.3) ** 2 + 2 * (y + 0.2) ** 2
    b0 = 9 - x * x - y * y
    assert phi_at(m, f, x, y) == pytest.approx(w * f0 / (w * f0 + b0), rel=1e-14)
    d = 1e-6
    g = grad_phi_at(m, f, x, y)
    assert g[0] == pytest.approx((phi_at(m, f, x + d, y) - phi_at(m, f, x - d, y)) / (2 * d), rel=1e-6)
    assert g[1] == pytest.approx((phi_at(m, f, x, y + d) - phi_at(m, f, x, y - d)) / (2 * d), rel=1e-6)
