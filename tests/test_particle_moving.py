"""The paper's moving-source run: the particle finds the source and tracks it to its final position."""

import dataclasses

import numpy as np
import pytest

from navesc_drake import load_scenario


def test_source_path_moves_for_over_a_minute_at_constant_speed():
    f = load_scenario("particle_moving").make_source_field()
    assert f.source_position(0.0) == (0.0, 0.0)
    assert f.source_position(10.0) == pytest.approx((0.0, 0.0))
    assert f.arrival_time() - 10.0 >= 60.0
    assert f.source_position(f.arrival_time()) == pytest.approx((-0.47, 0.38))
    assert f.source_position(500.0) == pytest.approx((-0.47, 0.38))
    t = np.linspace(10.0, f.arrival_time(), 2000)
    p = np.column_stack(f.source_position(t))
    speed = np.hypot(*np.diff(p, axis=0).T) / np.diff(t)
    assert np.all(speed <= 0.2 * (1 + 1e-9)) and np.median(speed) == pytest.approx(0.2, rel=1e-9)


def test_polyline_source_moves_at_constant_speed():
    from navesc_drake import SourceField

    f = SourceField(q=(1.0, 2.0), position=(0.0, 0.0), waypoints=((1.0, 0.0), (1.0, 1.0)), speed=0.5, start_time=2.0)
    assert f.source_position(2.0 + 1.0 / 0.5) == pytest.approx((1.0, 0.0))
    assert f.source_position(2.0 + 1.5 / 0.5) == pytest.approx((1.0, 0.5))
    assert f.arrival_time() == pytest.approx(6.0)
    assert f.f0(1.0, 1.0, t=100.0) == 0.0
    assert f.f0(2.0, 2.0, t=100.0) == pytest.approx(1.0 + 2.0)


def test_tracks_to_the_final_position_collision_free(moving_run):
    s = moving_run.summary
    final = np.array([-0.47, 0.38])
    assert np.hypot(*(moving_run.p_hat[-1] - final)) < 0.05
    assert s["reached"] and not s["collided"] and s["min_clearance_m"] > 0
    assert s["final_source"] == pytest.approx(list(final))


def test_summary_reports_tracking_error_over_time(moving_run):
    tr = moving_run.summary["tracking_error"]
    t, err = np.array(tr["t_s"]), np.array(tr["error_m"])
    assert len(t) == len(err) >= 150 and t[1] - t[0] == pytest.approx(1.0)
    # the error is against the source where it is at that time
    i = np.searchsorted(moving_run.t, t[12])
    expected = np.hypot(*(moving_run.p_hat[i] - np.array(moving_run.source[i])))
    assert err[12] == pytest.approx(expected)
    assert err[0] == pytest.approx(2.5)
    assert err[-1] < 0.1


def _motion(scenario):
    f = scenario.make_source_field()
    return f.start_time, f.arrival_time()


def test_follows_the_moving_source_within_0_8_m_over_the_second_half_of_its_motion(moving_run):
    t0, t1 = _motion(moving_run.scenario)
    half = (moving_run.t >= 0.5 * (t0 + t1)) & (moving_run.t <= t1)
    assert half.sum() > 1000 and moving_run.error[half].max() < 0.8


def _mirrored(scenario):
    """The same path run the other way round the circle: (x, y) -> (x, -y) about the circle's axis keeps
    the obstacles' clearance roughly but turns the circle counter-clockwise (with the skew)."""
    src = scenario.source
    waypoints = [[x, -y] for x, y in src.waypoints[:-1]] + [list(src.waypoints[-1])]
    return dataclasses.replace(scenario, source=dataclasses.replace(src, waypoints=waypoints))


@pytest.mark.parametrize("direction", ["clockwise", "counter-clockwise"])
def test_the_lag_is_the_averaged_models_prediction_skew_included(moving_run, direction):
    """Once the particle has caught up (45 s into the motion; it starts 2.5 m away) and while the source circles, |p_hat - p_s|
    stays within 25 % of the averaged model's |E| = v / |lambda - i Omega|. The two senses of the same
    circle are predicted 0.30 m and 0.47 m apart by the skew term alone, and both hold."""
    from navesc_drake import simulate
    from navesc_drake.analysis.tracking import predicted_lag

    r = moving_run if direction == "clockwise" else simulate(_mirrored(moving_run.scenario), duration=90.0)
    t0, t1 = _motion(r.scenario)
    window = (r.t >= t0 + 45.0) & (r.t <= t1 - 8.0)  # before the last turn off the circle
    t = r.t[window][::25]
    lag = np.hypot(*predicted_lag(r.scenario, t).T)
    measured = r.error[window][::25]
    assert np.all(np.abs(measured / lag - 1.0) < 0.25), (measured / lag).min()
    expected = {"clockwise": (0.25, 0.35), "counter-clockwise": (0.40, 0.55)}[direction]
    assert expected[0] < np.median(lag) < expected[1]


def test_the_compiled_loop_reads_p_s_from_a_trajectory_source_equal_to_the_closed_form():
    from navesc_drake.wiring.compiled_loop import build_compiled_loop
    from navesc_drake.wiring.names import System

    sc = load_scenario("particle_moving")
    loop = build_compiled_loop(sc)
    source = loop.compiled.replaced[System.SOURCE_TRAJECTORY]
    context = source.CreateDefaultContext()
    field = sc.make_source_field()
    for t in np.linspace(0.0, field.arrival_time() + 20.0, 997):
        context.SetTime(t)
        assert source.get_output_port(0).Eval(context) == pytest.approx(field.source_position(t), abs=1e-12)


def test_a_path_of_length_zero_is_a_static_source():
    from navesc_drake import SourceField

    f = SourceField(q=(1.0, 1.0), position=(1.0, 2.0), waypoints=((1.0, 2.0),), speed=0.2)
    assert f.is_static and f.final_position == (1.0, 2.0) and len(f.breakpoints()[0]) == 1


@pytest.mark.slow
@pytest.mark.parametrize("field", ["Gaussian", "InverseSquare", "LogDistance", "Plume"])
def test_every_source_field_tracks_the_moving_source(field):
    """The paper's moving source with each field of the agent's estimates right: p_hat ends within 5 cm of
    where f0 = 0 at the final position (the plume's peak, 9 mm downwind of it), with no collision, on the
    compiled path; the modular Diagram agrees with it to 1e-6 m over the first 12 s at a tight tolerance."""
    from pydrake.systems.analysis import SimulatorConfig

    from navesc_drake import simulate
    from navesc_drake.config import fields

    made = {"Gaussian": fields.Gaussian(sigma=1.5), "InverseSquare": fields.InverseSquare(),
            "LogDistance": fields.LogDistance(), "Plume": fields.Plume(wind=[0.0, 1.0])}[field]
    base = load_scenario("particle_moving")
    sc = dataclasses.replace(base, source=dataclasses.replace(base.source, field=made))
    r = simulate(sc)
    s = r.summary
    goal = np.array(sc.make_source_field().goal_position(500.0))
    assert s["run"]["implementation"] == "fast" and "fallback" not in s["run"]
    assert not s["collided"] and np.hypot(*(r.p_hat[-1] - goal)) < 0.05
    # the plume's f0 grows as exp(2 a (r - s)) off its axis: at 1e-10 the two paths' integration errors part by
    # 3.3e-6 m over 20 s, at 1e-12 by 4e-9 m over 15 s
    accuracy, step = (1e-12, 0.002) if field == "Plume" else (1e-10, 0.005)
    tight = dataclasses.replace(sc, simulator=SimulatorConfig(integration_scheme="runge_kutta5", accuracy=accuracy,
                                                              max_step_size=step))
    fast, modular = simulate(tight, 12.0), simulate(tight, 12.0, implementation="modular")  # the source moves from 10 s
    assert np.abs(fast.p_hat - modular.p_hat).max() < 1e-6
