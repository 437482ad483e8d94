"""The compiled loop (LeafSystems compiled in groups, the map as parameters, events found on the recorded
steps) is the same model as the modular Diagram of Python systems with witness functions and loggers."""

import dataclasses

import numpy as np
import pytest
from pydrake.symbolic import Expression, Variable, if_then_else, max as smax, min as smin, sin, sqrt
from pydrake.systems.analysis import SimulatorConfig

from navesc_drake import simulate
from navesc_drake.config.esc import Normalized, Paper
from navesc_drake.config.loading import bundled_scenarios, load_scenario
from navesc_drake.model.detection import Lidar, Proximity
from navesc_drake.model.disc import DiscObstacle
from navesc_drake.model.ellipse import EllipseObstacle
from navesc_drake.sim.hermite import sample
from navesc_drake.wiring.map_slots import QuadricSlot, map_parameters, symbolic_map
from navesc_drake.model.navigation import ObstacleMap
from navesc_drake.compiler.vectorize import vectorize
from navesc_drake.config.fields import Gaussian, LogDistance

pytestmark = pytest.mark.slow  # the whole module: a run of the full suite, not the fast tier

WINDOW_S = 3.5  # long enough for every bundled scenario's first discovery (the latest is at 2.6 s)
WINDOWS = {"turtlebot_unknown": 10.0}  # a 0.22 m/s robot comes within range of its first obstacle at 8.6 s


def tight(scenario):
    """The scenario integrated tightly enough that the two integrations differ far below 1e-6 m."""
    return dataclasses.replace(scenario, simulator=SimulatorConfig(
        integration_scheme="runge_kutta5", accuracy=1e-11, max_step_size=0.005, use_error_control=True))


@pytest.mark.parametrize("name", bundled_scenarios())
def test_compiled_loop_matches_the_modular_diagram(name):
    sc = tight(load_scenario(name))
    window = WINDOWS.get(name, WINDOW_S)
    fast = simulate(sc, duration=window)
    ref = simulate(sc, duration=window, implementation="modular")
    assert ref.summary["run"]["implementation"] == "modular"
    assert fast.summary["run"]["implementation"] == "fast" and "fallback" not in fast.summary["run"]
    assert fast.t.shape == ref.t.shape and np.array_equal(fast.t[:-1], ref.t[:-1])
    assert abs(fast.t[-1] - ref.t[-1]) < 1e-6  # the end, or the stop at a collision
    assert np.abs(fast.p_hat - ref.p_hat).max() < 1e-6
    assert np.abs(fast.q - ref.q).max() < 1e-6
    assert np.abs(fast.phi - ref.phi).max() < 1e-6
    if ref.pose is not None:
        assert np.abs(fast.pose - ref.pose).max() < 1e-6
        assert np.abs(fast.wheel_speeds - ref.wheel_speeds).max() < 1e-5  # rad/s, speeds up to 7.5
    a = fast.summary.get("map", {}).get("discoveries", [])
    b = ref.summary.get("map", {}).get("discoveries", [])
    assert [(d["obstacle"], d["k_after"]) for d in a] == [(d["obstacle"], d["k_after"]) for d in b]
    for da, db in zip(a, b):
        assert abs(da["time_s"] - db["time_s"]) < 1e-6
    assert bool(a) == sc.has_online_map  # the window holds a discovery


def _variant(name, **changes):
    sc = load_scenario(name)
    for path, value in changes.items():
        if "__" not in path:
            sc = dataclasses.replace(sc, **{path: value})
            continue
        head, field = path.split("__")
        sc = dataclasses.replace(sc, **{head: dataclasses.replace(getattr(sc, head), **{field: value})})
    return sc


VARIANTS = {  # combinations no bundled scenario has
    "normalized loop, online map, k from 0": lambda: _variant("particle_unknown_adaptive", esc__loop=Normalized(),
                                                              detection=Proximity(range=1.0)),
    "noisy measurement, online map": lambda: _variant("particle_unknown", source__noise_std=1e-3),
    "continuous loop, wheeled robot, partly known map": lambda: _variant("mecanum_partial", esc__loop=Paper()),
    "lidar on a wheeled robot": lambda: _variant("omni_unknown", detection=Lidar(max_range=1.0)),
    # the compiled loop reads p_s from Drake's TrajectorySource, the modular one from the polyline's closed form
    "a source moving along its polyline from t = 0": lambda: _variant("particle_moving", source__start_time=0.0),
    # the noise on y enters the sensor (f0 = g(y + w)): the Gain inside the measurement group
    "a Gaussian field, noise on y, moving source": lambda: _variant(
        "particle_moving", source__start_time=0.0, source__noise_std=1e-3,
        source__field=Gaussian(peak=2.0, sigma=1.5, estimate={"sigma": 1.4})),
    "a shadowed RSSI, online map": lambda: _variant(
        "particle_unknown", source__field=LogDistance(shadowing_db=2.0, correlation_m=1.0, seed=3)),
    "a shadowed RSSI in space": lambda: _variant(
        "particle_spheres", source__field=LogDistance(shadowing_db=2.0, correlation_m=1.0, seed=3)),
}


@pytest.mark.parametrize("label", VARIANTS)
def test_compiled_loop_matches_the_modular_diagram_off_the_bundle(label):
    sc = tight(VARIANTS[label]())
    fast = simulate(sc, duration=WINDOW_S)
    ref = simulate(sc, duration=WINDOW_S, implementation="modular")
    assert fast.summary["run"]["implementation"] == "fast" and "fallback" not in fast.summary["run"]
    assert np.abs(fast.p_hat - ref.p_hat).max() < 1e-6 and np.abs(fast.q - ref.q).max() < 1e-6
    assert np.abs(fast.phi - ref.phi).max() < 1e-6  # phi reads p_s: the TrajectorySource on the fast path
    if not sc.has_online_map:
        return
    a, b = fast.summary["map"]["discoveries"], ref.summary["map"]["discoveries"]
    assert [d["obstacle"] for d in a] == [d["obstacle"] for d in b] and a
    assert max(abs(da["time_s"] - db["time_s"]) for da, db in zip(a, b)) < 1e-6


@pytest.mark.parametrize("case", ["collision", "collision at a chunk end", "goal reached"])
def test_looking_ahead_for_events_gives_the_same_run(monkeypatch, case):
    """On a fixed map the runner integrates up to MAX_BATCH chunks before it looks for a collision. A
    collision found ahead (an obstacle the agent does not know, on its way: touched at 6.58 s, in the
    seventh chunk of the fourth look; touched 0.2 ms before a chunk end, where the joined chunks'
    interpolant differs from the chunk's own) and a stop at a chunk end (the goal held for 5 s) give the
    run of a look after every chunk: bit for bit up to the chunk of the contact, and from there to the
    contact within rounding (the redo's first step is the integrator's last step size, which a look ahead
    leaves elsewhere)."""
    from navesc_drake.sim import event_run

    sc = load_scenario("particle_static")
    where = {"collision": ([-0.138, 2.215], 0.05, 20.0), "collision at a chunk end":
             ([-0.02197943647443022, 2.313713662328013], 0.01, 10.0)}
    if case in where:
        center, radius, duration = where[case]
        unseen = dataclasses.replace(sc.world.obstacles[1], center=center, radius=radius, known=False)
        world = dataclasses.replace(sc.world, obstacles=list(sc.world.obstacles) + [unseen])
        sc = dataclasses.replace(sc, world=world, duration=duration)
    else:
        sc = dataclasses.replace(sc, stop_when_reached=True)
    ahead = simulate(sc)
    monkeypatch.setattr(event_run, "MAX_BATCH", 1)
    each = simulate(sc)
    assert np.array_equal(ahead.t[:-1], each.t[:-1])
    if case in where:
        assert ahead.stop is not None and ahead.stop["shape"] == each.stop["shape"]
        assert abs(ahead.stop["time_s"] - each.stop["time_s"]) < 1e-9
        before = ahead.t < np.floor(ahead.stop["time_s"] / event_run.CHUNK_S) * event_run.CHUNK_S
        assert np.array_equal(ahead.p_hat[before], each.p_hat[before])
        assert np.abs(ahead.p_hat - each.p_hat).max() < 1e-8 and np.abs(ahead.q - each.q).max() < 1e-8
    else:
        assert ahead.summary["stopped_when_reached_s"] == each.summary["stopped_when_reached_s"] < 150.0
        assert np.array_equal(ahead.p_hat, each.p_hat) and np.array_equal(ahead.phi, each.phi)
    assert ahead.summary["run"]["steps"] >= each.summary["run"]["steps"]  # the chunks looked past count


def test_logging_does_not_change_the_trajectory():
    """No logger ends a step: the same run logged every 0.01 s and every 0.004 s takes the same steps, so
    the samples at common times agree to rounding."""
    sc = load_scenario("particle_unknown")
    a = simulate(sc, duration=12.0)
    b = simulate(dataclasses.replace(sc, log_period=0.004), duration=12.0)
    assert a.summary["run"]["steps"] == b.summary["run"]["steps"]
    common = np.arange(0, 1201, 2) * 0.01
    ia = np.searchsorted(a.t, common - 1e-9)
    ib = np.searchsorted(b.t, common - 1e-9)
    assert np.abs(a.p_hat[ia] - b.p_hat[ib]).max() < 1e-12
    assert [d["time_s"] for d in a.summary["map"]["discoveries"]] == \
        [d["time_s"] for d in b.summary["map"]["discoveries"]]


def test_vectorized_expressions_match_evaluate():
    x, y = Variable("x"), Variable("y")
    exprs = [3 + 2 * x + x * y, 2 * x**2 * y**3, x / y, sin(x) * sqrt(y), smax(x, y) - smin(x, 1.0),
             if_then_else(x > y, x, y * y), x**y, Expression(2.5), -x]
    f = vectorize(exprs, [x, y])
    X, Y = np.linspace(0.1, 2, 7), np.linspace(2, 0.2, 7)
    for e, values in zip(exprs, f(X, Y)):
        np.testing.assert_allclose(values, [e.Evaluate({x: a, y: b}) for a, b in zip(X, Y)], rtol=1e-14)


def test_vectorized_tape_computes_a_repeated_subexpression_once():
    """A subexpression that recurs (here beta = (x - 1)^2 + y^2 - 0.25 in three expressions) takes one
    place on the tape, the values are still every expression's own, and constants that differ only in
    sign (0.0 and -0.0) or are NaN are not merged."""
    from navesc_drake.compiler.vectorize import _CONST, _Tape

    x, y = Variable("x"), Variable("y")
    beta = (x - 1.0) ** 2 + y**2 - 0.25
    exprs = [beta * x, beta / (1.0 + beta), sqrt(beta + 1.0), beta * x]
    tape = _Tape([x, y])
    roots = [tape.add(e) for e in exprs]
    alone = _Tape([x, y])
    alone.add(beta)
    assert roots[0] == roots[3] and len(tape.ops) < len(alone.ops) + 12
    f = vectorize(exprs, [x, y])
    X, Y = np.linspace(0.1, 2, 7), np.linspace(2, 0.2, 7)
    out = f(X, Y)
    assert out[0] is not out[3]
    for e, values in zip(exprs, out):
        np.testing.assert_allclose(values, [e.Evaluate({x: a, y: b}) for a, b in zip(X, Y)], rtol=1e-14)
    consts = _Tape([])
    assert len({consts._emit(_CONST, v) for v in (0.0, -0.0, float("nan"), float("nan"), 1.0)}) == 4


def test_quintic_hermite_is_exact_for_quintics_and_respects_pieces():
    rng = np.random.default_rng(3)
    breaks = np.linspace(0.0, 2.0, 22) + np.r_[0.0, rng.uniform(-0.03, 0.03, 20), 0.0]  # steps within 2x
    coef = rng.normal(size=6)
    p, dp = np.polynomial.Polynomial(coef), np.polynomial.Polynomial(coef).deriv()
    t = np.linspace(0, 2, 501)
    out = sample(breaks, p(breaks)[:, None], dp(breaks)[:, None], t)
    np.testing.assert_allclose(out[:, 0], p(t), rtol=0, atol=1e-10 * np.abs(p(t)).max())
    # |t - 1|^3 has a jump in its third derivative at 1: two pieces meeting there are exact cubics each
    b = np.r_[np.linspace(0, 1, 9), np.linspace(1, 2, 9)]
    v, d = (np.abs(b - 1) ** 3)[:, None], (3 * (b - 1) * np.abs(b - 1))[:, None]
    out = sample(b, v, d, t, starts=[0, 9])
    np.testing.assert_allclose(out[:, 0], np.abs(t - 1) ** 3, atol=1e-12)
    across = sample(np.r_[b[:9], b[10:]], np.r_[v[:9], v[10:]], np.r_[d[:9], d[10:]], t)
    assert np.abs(across[:, 0] - np.abs(t - 1) ** 3).max() > 1e-6  # one piece: the stencil crosses the kink


def test_a_step_cut_short_beside_a_long_one_does_not_amplify_the_data(monkeypatch):
    """Steps of 0.02 s, one cut to 1 ms and the next to 0.2 ms (an integrator's steps at a chunk's end), and
    a path that moves 1e-6 m inside the short step with zero slopes at its ends (it wiggles there): the
    interpolant stays within 1e-5 m of the data. A quintic across the 20:1 steps made 0.6 mm of it (the
    stencil rule off); still exact for a cubic, the cubic on the short steps being exact for it."""
    from navesc_drake.sim import hermite
    from navesc_drake.sim.hermite import step_speed_bounds

    b = np.r_[0.0, 0.02, 0.04, 0.06, 0.061, 0.0612, 0.0812, 0.1012]
    x = np.where(b > 0.0605, 1e-6, 0.0)[:, None]
    t = np.linspace(b[0], b[-1], 2001)
    assert np.abs(sample(b, x, np.zeros_like(x), t)).max() < 1e-5
    assert step_speed_bounds(b, x, np.zeros_like(x), None, [0])[1].max() < 1e-5  # the jumps at the switches
    cubic = np.polynomial.Polynomial([0.3, -1.0, 2.0, 5.0])
    out = sample(b, cubic(b)[:, None], cubic.deriv()(b)[:, None], t)
    np.testing.assert_allclose(out[:, 0], cubic(t), atol=1e-12)
    monkeypatch.setattr(hermite, "STEP_RATIO", np.inf)
    assert np.abs(sample(b, x, np.zeros_like(x), t)).max() > 1e-4  # 5.9e-4 m: 590 times the data


def test_a_jump_is_reported_only_where_the_stencil_switches_inside_a_step():
    """On uneven steps the switch between the two stencils, at the middle of the outer neighbours, can lie
    outside the step; one stencil then holds the whole step and there is no jump to report."""
    from navesc_drake.sim.hermite import stencil_switches, step_speed_bounds

    b = np.array([0.0, 0.02, 0.14, 0.16, 0.18, 0.30])
    x = np.random.default_rng(5).normal(scale=1e-3, size=(len(b), 1))
    jumps = step_speed_bounds(b, x, np.zeros_like(x), None, [0])[1]
    _, steps = stencil_switches(b)
    assert set(np.flatnonzero(jumps)) <= set(steps) and np.all(jumps[np.setdiff1d(np.arange(len(jumps)), steps)] == 0)


def test_a_map_slot_is_its_shape_or_nothing():
    """An active slot's beta equals the shape's own, an inactive one is 1 (it leaves beta alone)."""
    shapes = (DiscObstacle((0.5, -0.2), 0.3), EllipseObstacle((-1.0, 0.4), (0.5, 0.2), 0.7))
    base = ObstacleMap(load_scenario("particle_static").make_obstacle_map().workspace, (), 3.0)
    full = dataclasses.replace(base, obstacles=shapes)
    values = map_parameters(full, 0, 3)
    slots = [QuadricSlot(tuple(values[2 + 7 * j: 9 + 7 * j])) for j in range(3)]
    x, y = np.linspace(-2, 2, 41), np.linspace(1.5, -1.5, 41)
    for slot, shape in zip(slots, shapes):
        np.testing.assert_allclose(slot.beta(x, y), shape.beta(x, y), rtol=1e-15, atol=1e-15)
        for g_slot, g_shape in zip(slot.grad_beta(x, y), shape.grad_beta(x, y)):
            np.testing.assert_allclose(g_slot, g_shape, rtol=1e-15, atol=1e-15)
    assert np.all(slots[2].beta(x, y) == 1.0)
    m, p = symbolic_map(base, 3)
    assert len(p) == len(values) and len(m.obstacles) == 3


def test_a_map_that_outgrows_its_first_slots_is_compiled_again(monkeypatch):
    """A lidar map compiled with fewer slots than it comes to need (here one) is run again from t = 0
    with every slot it could need: the run stays compiled and matches the run compiled with them all
    from the start (an empty slot is beta_i = 1)."""
    from navesc_drake.model import online_map

    sc = load_scenario("particle_lidar")
    full = simulate(sc, duration=20.0)
    assert len(full.map_state.map.obstacles) >= 2
    monkeypatch.setattr(online_map.OnlineMap, "likely_entries", property(lambda self: 1))
    again = simulate(sc, duration=20.0)
    assert again.summary["run"]["implementation"] == "fast" and "fallback" not in again.summary["run"]
    assert "run again from t = 0" in again.summary["run"]["recompiled"] and "recompiled" not in full.summary["run"]
    assert again.summary["run"]["steps"] > full.summary["run"]["steps"]  # both runs counted
    assert again.summary["map"]["discoveries"] == full.summary["map"]["discoveries"]
    assert np.abs(again.p_hat - full.p_hat).max() < 1e-9


def test_a_map_that_outgrows_its_slots_runs_modular(monkeypatch):
    """The compiled map holds a fixed number of slots; a lidar map that splits into more entries than that
    is run again on the modular path, which says why, rather than failing."""
    from navesc_drake.model import online_map

    monkeypatch.setattr(online_map.OnlineMap, "max_entries", property(lambda self: 1))
    r = simulate(load_scenario("particle_lidar"), duration=5.0)
    assert r.summary["run"]["implementation"] == "modular"
    assert "outgrew its compiled slots" in r.summary["run"]["fallback"]
    assert len(r.summary["map"]["discoveries"]) >= 2
