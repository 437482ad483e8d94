"""The differential-drive robot (!Unicycle, the TurtleBot3 Burger): its kinematics against the closed form,
the wheel limit, the offset-point controller's exact tracking in the lag-free unsaturated limit, the
refusals, and the paper's loop driving it to the source."""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Sine

from navesc_drake import load_scenario, simulate
from navesc_drake.config.loading import parse_scenario
from navesc_drake.errors import ScenarioError
from navesc_drake.model.unicycle import DiffDrive, circle_radius, offset_point, offset_point_twist
from navesc_drake.systems import OffsetPointController, UnicyclePlant


def _circle_run(w_left, w_right, pose0=(0.3, -0.2, 0.7), duration=7.0):
    """The plant from pose0 with its wheels already at (w_L, w_R), commanded to hold them."""
    drive = DiffDrive()
    builder = DiagramBuilder()
    plant = builder.AddSystem(UnicyclePlant(drive, pose0, 0.0))
    v, omega = drive.twist(w_left, w_right)
    source = builder.AddSystem(ConstantVectorSource([v, omega]))
    builder.Connect(source.get_output_port(0), plant.GetInputPort("twist"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.get_mutable_integrator().set_target_accuracy(1e-12)
    context = simulator.get_mutable_context()
    plant.GetMyMutableContextFromRoot(context).SetContinuousState(list(pose0) + [w_left, w_right])
    simulator.AdvanceTo(duration)
    return drive, plant.GetMyContextFromRoot(context).get_continuous_state_vector().CopyToVector()


@pytest.mark.parametrize("w_left, w_right", [(2.0, 5.0), (6.0, -1.0), (-3.0, -4.5)])
def test_constant_wheel_speeds_drive_the_axle_on_the_closed_form_circle(w_left, w_right):
    """R = (track / 2)(w_R + w_L) / (w_R - w_L) about the centre R to the axle's left, turned by
    Omega = r (w_R - w_L) / track: x = c_x + R sin(theta), y = c_y - R cos(theta)."""
    x0, y0, th0 = 0.3, -0.2, 0.7
    drive, x = _circle_run(w_left, w_right, (x0, y0, th0))
    R = circle_radius(drive.track, w_left, w_right)
    assert R == pytest.approx(0.08 * (w_right + w_left) / (w_right - w_left))
    omega = drive.wheel_radius * (w_right - w_left) / drive.track
    cx, cy = x0 - R * math.sin(th0), y0 + R * math.cos(th0)
    th = th0 + omega * 7.0
    np.testing.assert_allclose(x[:3], [cx + R * math.sin(th), cy - R * math.cos(th), th], atol=1e-8)
    np.testing.assert_allclose(x[3:], [w_left, w_right], atol=1e-12)  # held: the lag has nothing to do


def test_the_wheel_limit_is_the_one_the_linear_and_angular_limits_imply():
    d = DiffDrive()  # the Burger: 0.22 m/s binds, w_max = 0.22 / 0.033 = 6.67 rad/s
    assert d.max_wheel_speed == pytest.approx(0.22 / 0.033)
    assert d.twist(d.max_wheel_speed, d.max_wheel_speed)[0] == pytest.approx(0.22)
    assert abs(d.twist(-d.max_wheel_speed, d.max_wheel_speed)[1]) == pytest.approx(2.75, abs=5e-3)
    assert abs(d.twist(-d.max_wheel_speed, d.max_wheel_speed)[1]) <= 2.84
    slow_turn = DiffDrive(max_turn_rate=1.0)  # now the angular limit binds
    assert slow_turn.max_wheel_speed == pytest.approx(1.0 * 0.16 / (2 * 0.033))
    g = d.wheel_geometry()
    assert g.speed_limits() == pytest.approx((0.22, 2 * 0.033 * d.max_wheel_speed / 0.16))
    assert g.turn_limit == 2.84 and g.linear_limit == 0.22


@pytest.mark.parametrize("v, omega", [(1.0, 3.0), (-0.5, 0.2), (0.05, -9.0)])
def test_a_command_beyond_the_limit_is_scaled_on_both_wheels_keeping_the_turn_ratio(v, omega):
    d = DiffDrive()
    w = d.saturated(*d.wheel_speeds(v, omega))
    assert max(abs(w[0]), abs(w[1])) == pytest.approx(d.max_wheel_speed)
    v2, omega2 = d.twist(*w)
    assert v2 / omega2 == pytest.approx(v / omega)  # the turn radius kept
    assert abs(v2) <= 0.22 * (1 + 1e-12) and abs(omega2) <= 2.84
    within = d.wheel_speeds(0.1, 0.5)
    assert d.saturated(*within) == pytest.approx(within)  # unchanged inside the limit


def test_the_offset_point_moves_at_the_commanded_velocity(rng):
    """b' = [[cos, -b sin], [sin, b cos]] (v, Omega) = u for the feedback-linearising twist."""
    for _ in range(50):
        th, ux, uy, b = rng.uniform(-4, 4), *rng.normal(size=2), rng.uniform(0.01, 1.0)
        v, om = offset_point_twist(th, ux, uy, b)
        bdot = (v * math.cos(th) - b * om * math.sin(th), v * math.sin(th) + b * om * math.cos(th))
        np.testing.assert_allclose(bdot, (ux, uy), atol=1e-12)
    assert offset_point(1.0, 2.0, math.pi / 2, 0.1) == pytest.approx((1.0, 2.1))


def _tracking_error(tau, b=0.08, gain=4.0, duration=5.0):
    """max |q_b - q_ref| of the controller and plant on a circle of radius 0.3 m at 0.5 rad/s, from the
    reference (no saturation: limits far above), the sensor on the steered point."""
    drive = DiffDrive(max_speed=100.0, max_turn_rate=1e3, time_constant=tau)
    builder = DiagramBuilder()
    a, w = 0.3, 0.5
    ref = builder.AddSystem(Sine([a, a], [w, w], [0.0, math.pi / 2]))  # (a sin wt, a cos wt)
    heading = 0.0  # along the reference's velocity at t = 0: (a w, 0)
    plant = builder.AddSystem(UnicyclePlant(drive, (0.0 - b, a, heading), b))
    ctrl = builder.AddSystem(OffsetPointController(gain, b))
    builder.Connect(ref.get_output_port(0), ctrl.GetInputPort("reference"))
    builder.Connect(ref.get_output_port(1), ctrl.GetInputPort("reference_velocity"))
    builder.Connect(plant.GetOutputPort("pose"), ctrl.GetInputPort("pose"))
    builder.Connect(ctrl.GetOutputPort("twist"), plant.GetInputPort("twist"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.get_mutable_integrator().set_target_accuracy(1e-7)
    context = simulator.get_mutable_context()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    x0 = plant_context.get_continuous_state_vector().CopyToVector()
    w0 = drive.wheel_speeds(*offset_point_twist(heading, a * w, 0.0, b))  # the wheels at b' = v_ref(0)
    plant_context.SetContinuousState(np.r_[x0[:3], w0])
    worst = 0.0
    for t in np.linspace(0.05, duration, 50):
        simulator.AdvanceTo(t)
        q = plant.GetOutputPort("q").Eval(plant_context)
        worst = max(worst, math.hypot(q[0] - a * math.sin(w * t), q[1] - a * math.cos(w * t)))
    return worst


@pytest.mark.slow
def test_the_offset_point_tracks_its_reference_exactly_in_the_lag_free_limit():
    """With the wheel lag tau the error is O(tau): it halves with tau, and goes to 0 with it (2e-4 m at
    tau = 0.02 s on a 0.3 m circle)."""
    e1, e2, e3 = _tracking_error(2e-2), _tracking_error(1e-2), _tracking_error(5e-3)
    assert e1 < 3e-4
    assert e2 / e1 == pytest.approx(0.5, rel=0.1) and e3 / e2 == pytest.approx(0.5, rel=0.1)


def test_the_systems_are_scalar_generic():
    """The plant's derivatives and outputs, and the controller's twist, are the same numbers in float, in
    AutoDiffXd (values) and in Expression (evaluated), at a state with the wheels turning."""
    from pydrake.autodiffutils import AutoDiffXd
    from pydrake.symbolic import Expression

    rng = np.random.default_rng(4)
    plant = UnicyclePlant(DiffDrive(), (0.0, 0.0, 0.3), 0.08)
    x, twist = np.r_[0.4, -0.2, 0.7, 3.0, 5.5], np.array([0.15, 1.2])
    controller = OffsetPointController(4.0, 0.08)
    inputs = [rng.normal(size=2), rng.normal(size=2), np.r_[0.1, 0.2, 0.4]]

    def values(system, state, feed, convert):
        c = system.CreateDefaultContext()
        if state is not None:
            c.SetContinuousState([convert(v) for v in state])
        for i, u in enumerate(feed):
            system.get_input_port(i).FixValue(c, [convert(v) for v in u])
        out = [system.get_output_port(j).Eval(c) for j in range(system.num_output_ports())]
        if state is not None:
            out.append(system.EvalTimeDerivatives(c).CopyToVector())
        as_float = {float: float, AutoDiffXd: lambda v: v.value(), Expression: lambda v: v.Evaluate()}[convert]
        return np.concatenate([[as_float(v) for v in o] for o in out])

    for system, state, feed in ((plant, x, [twist]), (controller, None, inputs)):
        expected = values(system, state, feed, float)
        assert np.abs(values(system.ToAutoDiffXd(), state, feed, AutoDiffXd) - expected).max() < 1e-14
        assert np.abs(values(system.ToSymbolic(), state, feed, Expression) - expected).max() < 1e-14
    with pytest.raises(ValueError, match="ahead of the axle"):
        OffsetPointController(4.0, 0.0)


SCENARIO = """
name: u
world: {workspace: {center: [0.0, 0.0], radius: 3.0}, obstacles: []}
esc: {omega: 1.0, alpha: 0.1, C: -20.0, h: 0.5}
start: [0.0, 1.0]
log_period: 0.05
robot: !Unicycle {ROBOT}
"""


@pytest.mark.parametrize("robot, expected", [
    ("track: 0.0", "robot.track: must be positive, got 0"),
    ("wheel_radius: -0.03", "robot.wheel_radius: must be positive"),
    ("max_speed: .nan", "robot.max_speed: must be positive"),
    ("offset: 0.0", "robot.offset: must be from 1e-3 to 10 m ahead of the axle"),
    ("sensor_offset: 20.0", "robot.sensor_offset: must be within 10 m"),
    ("tracking_gain: -1.0", "robot.tracking_gain: must be >= 0"),
    ("footprint: !Point {}", "robot.footprint: a unicycle's footprint has extent"),
    ("footprint: !Circle {radius: 0.0}", "robot.footprint.radius: must be from 1e-6"),
    ("wheels: 2", "robot.wheels: unknown key"),
])
def test_bad_values_are_refused_in_one_line_naming_the_file_and_field(robot, expected):
    with pytest.raises(ScenarioError) as err:
        parse_scenario(SCENARIO.replace("ROBOT", robot), "u.yaml")
    message = str(err.value)
    assert expected in message and "u.yaml" in message and "\n" not in message


def test_the_unicycle_is_refused_in_space_in_one_line():
    space = SCENARIO.replace("center: [0.0, 0.0]", "center: [0.0, 0.0, 0.0]").replace("[0.0, 1.0]", "[0.0, 1.0, 0.0]")
    space += "source: {position: [0.0, 0.0, 0.0]}\n"
    with pytest.raises(ScenarioError, match=r"robot: !Unicycle is a planar wheeled base; in space the robot is "
                                            r"!Particle \{\} or !Quadrotor \{...\}$"):
        parse_scenario(space.replace("ROBOT", ""), "u.yaml")


def test_the_footprint_at_t0_is_checked_about_the_axle_behind_the_steered_point():
    """q(0) = (0, 0.9), an obstacle's boundary at y = 0.77: a disc of 0.105 m about q(0) clears it by
    0.025 m, but at heading 90 degrees the axle is 0.08 m behind q(0), at (0, 0.82), and the robot's disc
    overlaps it by 0.055 m; at 180 degrees the axle is at (0.08, 0.9), clear."""
    text = SCENARIO.replace("obstacles: []", "obstacles: [{center: [0.0, 0.5], radius: 0.27}]")
    sc = parse_scenario(text.replace("ROBOT", "heading_deg: 180.0"), "u.yaml")  # axle at (0.08, 0.9): clear
    assert sc.robot.start_pose((0.0, 0.9)) == pytest.approx((0.08, 0.9, math.pi))
    with pytest.raises(ScenarioError, match="start: the robot at t = 0 .* touches world.obstacles"):
        parse_scenario(text.replace("ROBOT", "heading_deg: 90.0"), "u.yaml")  # axle at (0, 0.82)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["turtlebot_known", "turtlebot_unknown"])
def test_the_turtlebot_reaches_the_source_without_collision_within_its_limits(name):
    sc = load_scenario(name)
    r = simulate(sc)
    s = r.summary
    assert s["run"]["implementation"] == "fast" and "fallback" not in s["run"]
    assert s["status"] == "completed" and not s["collided"] and s["min_clearance_m"] > 0.3
    assert s["reached"] and s["goal_tolerance_m"] == sc.robot.footprint.radius == 0.105
    assert s["final_error_m"] < 0.01 and s["time_to_reach_s"] < 200.0
    # the limits at every logged sample, within the integrator's accuracy (stated in the summary)
    robot, d = s["robot"], sc.robot.drive()
    tol = robot["limits_tolerance_rel"]
    assert tol == sc.simulator.accuracy and robot["limits_respected"]
    assert np.abs(r.wheel_speeds).max() == robot["max_wheel_speed_rad_s"] <= d.max_wheel_speed * (1 + tol)
    v, om = d.twist(r.wheel_speeds[:, 0], r.wheel_speeds[:, 1])
    assert np.abs(v).max() <= 0.22 * (1 + tol) and np.abs(om).max() <= 2.84
    assert robot["max_wheel_speed_rad_s"] > 0.99 * d.max_wheel_speed  # the limit is met, and holds
    # the sensor 0.08 m ahead of the axle, the footprint centred on the axle
    heading = np.c_[np.cos(r.pose[:, 2]), np.sin(r.pose[:, 2])]
    np.testing.assert_allclose(r.q, r.pose[:, :2] + 0.08 * heading, atol=1e-9)
    if sc.has_online_map:
        assert s["map"]["discovered_obstacles"]


@pytest.mark.slow
def test_the_turtlebots_periodic_orbit_turns_once_a_period_and_the_shooting_converges():
    """The differential drive follows the dither's circle, so its heading gains 2 pi a period: the shooting
    takes the heading modulo 2 pi (it stalled at a residual of 6.2 before), converges to 1e-12, and the
    orbit's p_hat is at the source. Its slow pair, -0.249 +- 0.306i, against the averaged model with the plant,
    -0.275 +- 0.374i (first-order averaging at omega = 1 rad/s, 2.7 times the slow rate; the other slow
    exponents, -0.806 +- 0.070i, against -0.633)."""
    from navesc_drake.analysis.floquet import floquet_analysis
    from navesc_drake.analysis.plant_averaging import linearize_averaged_with_plant

    sc = load_scenario("turtlebot_known")
    fl = floquet_analysis(sc)
    assert fl.newton_residuals[-1] < 1e-10
    names = fl.state_names
    p_hat = fl.orbit_initial_state[[names.index("p_hat_x"), names.index("p_hat_y")]]
    assert np.linalg.norm(p_hat - np.asarray(sc.source.position)) < 1e-3
    pair = [x for x in linearize_averaged_with_plant(sc).eigenvalues_full if -1.0 < x.real < 0 and x.imag > 0]
    assert len(pair) == 1
    nearest = min(fl.exponents, key=lambda x: abs(x - pair[0]))
    assert abs(nearest.real - pair[0].real) < 0.15 * abs(pair[0].real)  # 9.5 %
    assert abs(nearest - pair[0]) < 0.2 * abs(pair[0])  # 15.6 %


@pytest.mark.slow
def test_without_anti_windup_the_centre_outruns_the_turtlebot():
    sc = load_scenario("turtlebot_known")
    r = simulate(dataclasses.replace(sc, robot=dataclasses.replace(sc.robot, anti_windup=False)))
    assert not r.summary["reached"] and r.summary["final_error_m"] > 1.0


@pytest.mark.slow
def test_the_sampled_loop_drives_the_unicycle_the_same_on_both_paths_and_reaches():
    import dataclasses

    from navesc_drake import load_scenario, simulate
    from navesc_drake.config.esc import Sampled

    sc = load_scenario("turtlebot_known")
    sc = dataclasses.replace(sc, esc=dataclasses.replace(sc.esc, loop=Sampled(20.0)))
    fast, modular = simulate(sc, duration=10.0), simulate(sc, duration=10.0, implementation="modular")
    assert np.abs(fast.q - modular.q).max() < 1e-6 and np.abs(fast.p_hat - modular.p_hat).max() < 1e-6
    r = simulate(sc)
    s = r.summary
    assert s["reached"] and not s["collided"] and s["robot"]["limits_respected"]


def test_the_wheels_deliver_at_most_their_limit_whatever_the_state():
    """A lag state past w_max (an integrator's overshoot) is delivered as sat(w): the logged wheel speeds and
    the kinematics stay within the limit; below it the state is delivered as it is."""
    from navesc_drake.model.unicycle import DiffDrive
    from navesc_drake.systems.plants.unicycle_plant import UnicyclePlant

    drive = DiffDrive()
    plant = UnicyclePlant(drive, (0.0, 0.0, 0.3))
    ctx = plant.CreateDefaultContext()
    plant.get_input_port(0).FixValue(ctx, [0.0, 0.0])
    w = drive.max_wheel_speed
    for state, delivered in [((1.001 * w, 0.5 * w), (w, 0.5 * w / 1.001)), ((0.3 * w, -0.2 * w), (0.3 * w, -0.2 * w))]:
        ctx.SetContinuousState([0.0, 0.0, 0.3, *state])
        out = plant.GetOutputPort("wheel_speeds").Eval(ctx)
        assert out == pytest.approx(delivered, rel=1e-15)
        v, omega = drive.twist(*delivered)
        d = plant.EvalTimeDerivatives(ctx).CopyToVector()
        assert d[:3] == pytest.approx([v * np.cos(0.3), v * np.sin(0.3), omega], rel=1e-15)
