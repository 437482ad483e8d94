"""Wheeled robots: kinematics, the paper's robot runs, limits, anti-windup and the filter reset."""

import dataclasses

import numpy as np
import pytest

from navesc_drake import load_scenario, simulate
from navesc_drake.errors import ScenarioError
from navesc_drake.model.mecanum import mecanum_geometry
from navesc_drake.systems import BaseCommand, WheeledPlant
from navesc_drake.model.omni import omni_geometry

pytestmark = pytest.mark.slow  # the whole module: a run of the full suite, not the fast tier


@pytest.mark.parametrize("make", [mecanum_geometry, omni_geometry])
def test_forward_of_inverse_is_identity(make, rng):
    g = make()
    for _ in range(20):
        tw = rng.normal(size=3)
        np.testing.assert_allclose(g.twist(g.wheel_speeds(tw)), tw, atol=1e-12)


def test_textbook_wheel_patterns():
    m = mecanum_geometry()
    R, l = 0.127, 0.25 + 0.274
    np.testing.assert_allclose(m.wheel_speeds([1, 0, 0]), np.full(4, 1 / R))  # all forward
    np.testing.assert_allclose(m.wheel_speeds([0, 1, 0]), np.array([-1, 1, 1, -1]) / R)  # strafe: diagonal pairs
    np.testing.assert_allclose(m.wheel_speeds([0, 0, 1]), np.array([-1, 1, -1, 1]) * l / R)  # spin: left vs right
    o = omni_geometry()
    np.testing.assert_allclose(o.wheel_speeds([0, 0, 1]), np.full(3, 0.15 / 0.03))  # spin: all equal
    w = o.wheel_speeds([1, 0, 0])  # pure x: the wheel at 0 degrees idles, the others oppose
    assert w[0] == pytest.approx(0, abs=1e-12) and w[1] == pytest.approx(-w[2])
    w = o.wheel_speeds([0, 1, 0])  # pure y: the wheel at 0 degrees drives, the others give half back
    assert w[1] == pytest.approx(w[2]) and w[0] == pytest.approx(-2 * w[1])


def test_mpo500_wheel_limit_matches_the_published_top_speed():
    g = mecanum_geometry()
    assert g.max_wheel_speed * g.wheel_radius == pytest.approx(0.9576, abs=1e-3)  # Neobotix: 0.9 m/s max


@pytest.mark.parametrize("heading", [0.0, 0.3])
def test_plant_saturates_and_holds_heading(heading):
    """A 2 m/s command along world x: the linear limit cuts it to 0.8 m/s; at heading 0.3 rad that needs a
    strafe whose wheel speeds exceed 7.54 rad/s, so the wheel limit scales all wheels down, keeping the
    direction. The heading is held."""
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

    g = mecanum_geometry()
    builder = DiagramBuilder()
    p = builder.AddSystem(WheeledPlant(g, (0.0, 0.0, heading)))
    command = builder.AddSystem(BaseCommand(g, heading))
    source = builder.AddSystem(ConstantVectorSource([2.0, 0.0]))
    builder.Connect(source.get_output_port(0), command.GetInputPort("velocity"))
    builder.Connect(p.GetOutputPort("pose"), command.GetInputPort("pose"))
    builder.Connect(command.GetOutputPort("twist"), p.GetInputPort("twist"))
    sim = Simulator(builder.Build())
    sim.AdvanceTo(3.0)
    x = p.GetMyContextFromRoot(sim.get_context()).get_continuous_state_vector().CopyToVector()
    assert x[2] == pytest.approx(heading, abs=1e-6)
    c, s = np.cos(heading), np.sin(heading)
    twist = g.twist(x[3:])
    v_world = np.array([c * twist[0] - s * twist[1], s * twist[0] + c * twist[1]])
    need = np.abs(g.wheel_speeds([0.8 * c, -0.8 * s, 0.0])).max()  # wheels for 0.8 m/s along world x
    expected = 0.8 * min(1.0, g.max_wheel_speed / need)
    np.testing.assert_allclose(v_world, [expected, 0.0], atol=1e-6)
    assert np.abs(x[3:]).max() <= g.max_wheel_speed * (1 + 1e-9)
    assert (expected < 0.8) == (heading > 0)


def check_robot_run(r, tolerance=0.2):
    s = r.summary
    assert s["status"] == "completed"
    assert np.hypot(*(r.p_hat[-1] - r.source[-1])) <= tolerance
    assert s["min_clearance_m"] > 0 and not s["collided"]  # the real footprint against the real obstacles
    assert s["robot"]["limits_respected"]
    assert s["robot"]["max_wheel_speed_rad_s"] <= s["robot"]["wheel_speed_limit_rad_s"] * (1 + 1e-9)


@pytest.fixture(scope="module")
def partial_run():
    return simulate(load_scenario("mecanum_partial"))


@pytest.mark.parametrize("name", ["mecanum_known", "mecanum_unknown"])
def test_mecanum_runs(name):
    sc = load_scenario(name)
    assert sc.duration <= 150
    check_robot_run(simulate(sc))


def test_mecanum_unknown_as_the_paper_ran_it():
    """The paper's sampled ESC (omega_s = 10 omega) on the unknown map: slower than the continuous loop, it
    reaches the source collision-free after 150 s, having found four obstacles at k = 4."""
    r = simulate(load_scenario("mecanum_unknown_sampled"))
    check_robot_run(r)
    assert 150.0 < r.summary["time_to_reach_s"] < 200.0
    assert r.summary["map"]["k"] == len(r.summary["map"]["discoveries"]) == 4


def test_mecanum_partial(partial_run):
    assert partial_run.scenario.duration <= 150
    check_robot_run(partial_run)
    assert len(partial_run.summary["map"]["discoveries"]) == 2  # the two unknown obstacles


def test_omni_unknown():
    sc = load_scenario("omni_unknown")
    assert sc.duration <= 200
    r = simulate(sc)
    check_robot_run(r)
    assert r.summary["robot"]["max_axis_speed_m_s"] <= 0.6 * (1 + 1e-6)
    from navesc_drake.model.k_policy import local_minima

    n = len(r.summary["map"]["discoveries"])
    assert n >= 1 and r.summary["map"]["k"] >= n + 1  # the adaptive policy: above the +1 rule's k = n
    assert not local_minima(r.final_map, sc.make_source_field())


def test_anti_windup_is_what_keeps_mecanum_partial_inside(partial_run):
    """With neither anti-windup nor the filter reset, or with the reset alone, the ESC centre runs off
    at a map update (C = -200) and the robot follows it into the wall; anti-windup alone keeps it."""
    base = load_scenario("mecanum_partial")

    def variant(anti_windup, bumpless):
        sc = dataclasses.replace(
            base,
            robot=dataclasses.replace(base.robot, anti_windup=anti_windup),
            navigation=dataclasses.replace(base.navigation, bumpless=bumpless),
        )
        return simulate(sc)

    neither = variant(False, False)
    assert neither.summary["status"] == "left_workspace" and neither.summary["stop_time_s"] < 150
    assert np.all(np.isfinite(neither.p_hat))
    reset_only = variant(False, True)
    assert reset_only.summary["collided"]
    windup_only = variant(True, False)
    check_robot_run(windup_only)
    check_robot_run(partial_run)  # both (the default)


def test_sensor_reads_at_the_robot_not_at_the_reference(partial_run):
    """phi logged is phi at the robot's actual position, which lags the reference (the dither alone is
    alpha omega = 1.18 m/s, above the 0.8 m/s limit)."""
    r = partial_run
    i = slice(len(r.t) // 2, None)
    assert np.all(np.isfinite(r.phi))
    ref_offset = np.hypot(*(r.q[i] - r.p_hat[i]).T)
    assert ref_offset.max() < 0.15  # it cannot get out to the 0.15 m dither circle


def test_the_papers_plus_one_rule_stops_at_a_spurious_minimum_in_the_omni_world():
    """omni_unknown_increment: after the three inner obstacles the +1 rule holds k = 3, whose phi has a
    spurious local minimum (found by the descent check), and the ESC centre settles on it; the adaptive
    policy of omni_unknown raises k to 4 there instead."""
    from navesc_drake.model.k_policy import local_minima

    r = simulate(load_scenario("omni_unknown_increment"))
    s = r.summary
    assert not s["reached"] and not s["collided"] and s["map"]["k"] == 3.0
    minima = local_minima(r.final_map, r.scenario.make_source_field())
    assert minima and min(np.hypot(*(np.array(m) - r.p_hat[-1])) for m in minima) < 0.05


def test_without_anti_windup_mecanum_known_leaves_the_workspace():
    """The YAML's reason for the cap: with no map update at all, C = -200 runs the centre away from a robot
    held to 0.8 m/s, and the robot follows it out of the workspace."""
    base = load_scenario("mecanum_known")
    sc = dataclasses.replace(base, robot=dataclasses.replace(base.robot, anti_windup=False))
    s = simulate(sc).summary
    assert s["status"] == "left_workspace" and 30.0 < s["stop_time_s"] < 36.0
    assert base.robot.anti_windup  # the bundled run keeps the cap


def test_without_the_position_loop_the_esc_loses_the_gradient():
    """tracking_gain 0 (feed-forward only, a cmd_vel node): the saturated robot falls behind its probe, the
    sensor reads where the robot is, and the ESC centre wanders off; the robot still collides with nothing."""
    base = load_scenario("mecanum_known")
    sc = dataclasses.replace(base, robot=dataclasses.replace(base.robot, tracking_gain=0.0))
    s = simulate(sc).summary
    assert s["status"] == "completed" and not s["reached"] and s["final_error_m"] > 1.0
    bad = dataclasses.replace(base, robot=dataclasses.replace(base.robot, tracking_gain=-1.0))
    with pytest.raises(ScenarioError, match="tracking_gain"):
        simulate(bad)
