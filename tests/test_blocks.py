"""Unit tests of four LeafSystems, each built alone (in the style of Drake's own system tests):
fixed inputs on a default Context, then outputs / discrete updates / witness values compared with the
closed form of the module's equation, written again here independently of the package.

* TrackingController            v_cmd = v_ref + K_p (q_ref - q)   (float, AutoDiffXd, Expression)
* DiscreteDemodulatorIntegrator p_hat[n+1] = p_hat[n] + T_s C z(omega t_n) e[n], held command, anti-windup
* ObstacleDetector              proximity witness, initialization discovery, k policy, bumpless offset,
                                state in the Context, lidar circle fit
* CollisionMonitor              witness values beta_i(q) / footprint clearances, contact time in a run
"""

import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd, ExtractGradient, ExtractValue, InitializeAutoDiff
from pydrake.symbolic import Expression, Variable
from pydrake.systems.analysis import Simulator, SimulatorStatus
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Multiplexer

from navesc_drake.model.detection import Lidar, Proximity
from navesc_drake.model.disc import DiscObstacle, DiscWorkspace
from navesc_drake.model.footprint import Circle, Point, Rectangle
from navesc_drake.model.k_policy import Fixed, Increment
from navesc_drake.model.navigation import ObstacleMap, phi_value
from navesc_drake.model.source_field import SourceField
from navesc_drake.model.world import World
from navesc_drake.systems import (
    CollisionMonitor,
    DiscreteDemodulatorIntegrator,
    ObstacleDetector,
    ParticlePlant,
    SourceSensor,
    TrackingController,
    TrackingController_,
)

# --------------------------------------------------------------------------------------------------
# 1. TrackingController
# --------------------------------------------------------------------------------------------------

K_P = 2.5
Q_REF = np.array([1.0, -0.5])
V_REF = np.array([0.3, 0.2])
Q = np.array([0.4, 0.1])
# v_cmd = v_ref + K_p (q_ref - q), by hand: (0.3 + 2.5 * 0.6, 0.2 + 2.5 * (-0.6))
V_CMD = np.array([0.3 + 2.5 * 0.6, 0.2 - 2.5 * 0.6])


def _fix_tracking_inputs(system, context, q_ref, v_ref, q):
    system.GetInputPort("reference").FixValue(context, q_ref)
    system.GetInputPort("reference_velocity").FixValue(context, v_ref)
    system.GetInputPort("q").FixValue(context, q)


def test_tracking_controller_output_is_feedforward_plus_proportional_feedback():
    system = TrackingController(K_P)
    context = system.CreateDefaultContext()
    _fix_tracking_inputs(system, context, Q_REF, V_REF, Q)
    v = system.GetOutputPort("velocity").Eval(context)
    np.testing.assert_allclose(v, V_CMD, rtol=0, atol=1e-15)
    # on the reference (q = q_ref) the command is the pure feed-forward v_ref
    system.GetInputPort("q").FixValue(context, Q_REF)
    np.testing.assert_array_equal(system.GetOutputPort("velocity").Eval(context), V_REF)


@pytest.mark.parametrize("make", [lambda: TrackingController_[AutoDiffXd](K_P),
                                  lambda: TrackingController(K_P).ToAutoDiffXd()],
                         ids=["template", "ToAutoDiffXd"])
def test_tracking_controller_autodiff_jacobian_is_minus_gain_identity(make):
    """d v_cmd / d q = -K_p I and d v_cmd / d q_ref = +K_p I, by AutoDiffXd through the system."""
    system = make()
    context = system.CreateDefaultContext()
    # derivatives w.r.t. (q_ref, q): 4 independent variables
    x = InitializeAutoDiff(np.concatenate([Q_REF, Q]))[:, 0]
    v_ref = np.array([AutoDiffXd(V_REF[0], np.zeros(4)), AutoDiffXd(V_REF[1], np.zeros(4))])
    _fix_tracking_inputs(system, context, x[:2], v_ref, x[2:])
    v = system.GetOutputPort("velocity").Eval(context)
    np.testing.assert_allclose(ExtractValue(v)[:, 0], V_CMD, rtol=0, atol=1e-15)
    J = ExtractGradient(v)
    np.testing.assert_array_equal(J[:, :2], K_P * np.eye(2))
    np.testing.assert_array_equal(J[:, 2:], -K_P * np.eye(2))


def test_tracking_controller_symbolic_output_is_the_affine_law():
    system = TrackingController(K_P).ToSymbolic()
    context = system.CreateDefaultContext()
    qx, qy = Variable("qx"), Variable("qy")
    _fix_tracking_inputs(system, context, [Expression(Q_REF[0]), Expression(Q_REF[1])],
                         [Expression(V_REF[0]), Expression(V_REF[1])], [Expression(qx), Expression(qy)])
    v = system.GetOutputPort("velocity").Eval(context)
    env = {qx: Q[0], qy: Q[1]}
    np.testing.assert_allclose([v[0].Evaluate(env), v[1].Evaluate(env)], V_CMD, rtol=0, atol=1e-15)
    # and it is affine in q with slope -K_p (exactly)
    assert v[0].Differentiate(qx).Evaluate() == -K_P and v[0].Differentiate(qy).Evaluate() == 0.0
    assert v[1].Differentiate(qy).Evaluate() == -K_P and v[1].Differentiate(qx).Evaluate() == 0.0


# --------------------------------------------------------------------------------------------------
# 2. DiscreteDemodulatorIntegrator
# --------------------------------------------------------------------------------------------------

OMEGA, ALPHA, C_GAIN = 3.0, 0.2, 1.5
T_S = 2 * math.pi / (10 * OMEGA)
P_HAT0 = (0.1, -0.3)


def z(tau):
    return np.array([math.sin(tau), -math.cos(tau)])


def _integrator(max_speed=None):
    return DiscreteDemodulatorIntegrator(OMEGA, ALPHA, C_GAIN, T_S, P_HAT0, max_speed=max_speed)


def _one_update(system, t_n, p_hat, e, junk=(9.0, -9.0, 7.0, -7.0, 5.0)):
    """The unique periodic update from state (p_hat, junk) at time t_n with input e."""
    context = system.CreateDefaultContext()
    context.SetTime(t_n)
    # v, r and t_n of the previous sample must not enter the update: fill them with junk
    context.SetDiscreteState(np.concatenate([p_hat, junk]))
    system.GetInputPort("e").FixValue(context, [e])
    return system.EvalUniquePeriodicDiscreteUpdate(context).get_vector(0).CopyToVector()


def test_discrete_integrator_default_state_is_p_hat0_and_the_reference_at_t0():
    system = _integrator()
    x = system.CreateDefaultContext().get_discrete_state_vector().CopyToVector()
    # [p_hat0, v = 0, r = p_hat0 + alpha z(0) = p_hat0 + alpha (0, -1), t_0 = 0]
    np.testing.assert_array_equal(x, [0.1, -0.3, 0.0, 0.0, 0.1, -0.3 - 0.2, 0.0])


@pytest.mark.parametrize("n, e", [(0, 0.7), (7, 0.7), (13, -1.1), (3, 0.0)])
def test_discrete_integrator_update_is_forward_euler_and_hold(n, e):
    system = _integrator()
    t_n = n * T_S + 0.0123  # any sample time: the update reads the context's clock
    p_hat = np.array([0.3, -0.4])
    x = _one_update(system, t_n, p_hat, e)
    zn, zn1 = z(OMEGA * t_n), z(OMEGA * (t_n + T_S))
    p_next = p_hat + T_S * C_GAIN * zn * e
    r_n = p_hat + ALPHA * zn
    v_n = (p_next + ALPHA * zn1 - r_n) / T_S
    np.testing.assert_allclose(x[0:2], p_next, rtol=0, atol=1e-15)
    np.testing.assert_allclose(x[2:4], v_n, rtol=0, atol=1e-13)
    np.testing.assert_allclose(x[4:6], r_n, rtol=0, atol=1e-15)
    assert x[6] == t_n


def test_discrete_integrator_anti_windup_caps_the_increment_keeping_its_direction():
    t_n, e = 4 * T_S + 0.05, 0.7
    p_hat = np.array([0.3, -0.4])
    raw = C_GAIN * z(OMEGA * t_n) * e  # |raw| = C |e| = 1.05 (|z| = 1)
    assert np.linalg.norm(raw) == pytest.approx(1.05, abs=1e-15)
    v_max = 0.5
    x = _one_update(_integrator(max_speed=v_max), t_n, p_hat, e)
    step = x[0:2] - p_hat
    assert np.linalg.norm(step) == pytest.approx(T_S * v_max, rel=1e-12)
    np.testing.assert_allclose(step / np.linalg.norm(step), raw / np.linalg.norm(raw), rtol=0, atol=1e-12)
    # the held command follows the capped centre: v = (p_hat[n+1] + alpha z_{n+1} - r_n) / T_s
    v_n = (x[0:2] + ALPHA * z(OMEGA * (t_n + T_S)) - (p_hat + ALPHA * z(OMEGA * t_n))) / T_S
    np.testing.assert_allclose(x[2:4], v_n, rtol=0, atol=1e-13)
    # a cap above |C z e| changes nothing: identical to no cap at all
    free = _one_update(_integrator(max_speed=None), t_n, p_hat, e)
    loose = _one_update(_integrator(max_speed=1.06), t_n, p_hat, e)
    np.testing.assert_allclose(loose, free, rtol=0, atol=1e-15)
    np.testing.assert_allclose(free[0:2] - p_hat, T_S * raw, rtol=0, atol=1e-15)


def test_discrete_integrator_outputs_between_samples():
    system = _integrator()
    context = system.CreateDefaultContext()
    p_hat, v, r, t_n = np.array([0.25, 0.5]), np.array([-0.6, 0.8]), np.array([0.2, 0.35]), 1.7
    context.SetDiscreteState(np.concatenate([p_hat, v, r, [t_n]]))
    for t in (t_n, t_n + 0.3 * T_S, t_n + 0.99 * T_S):
        context.SetTime(t)
        np.testing.assert_allclose(system.GetOutputPort("reference").Eval(context), r + (t - t_n) * v,
                                   rtol=0, atol=1e-15)
        np.testing.assert_array_equal(system.GetOutputPort("reference_velocity").Eval(context), v)
        np.testing.assert_array_equal(system.GetOutputPort("p_hat").Eval(context), p_hat)


def test_discrete_integrator_held_reference_lands_on_the_next_probe_point():
    """After an update at t_n the reference output reaches p_hat[n+1] + alpha z(omega t_{n+1}) at t_{n+1}."""
    system = _integrator()
    t_n, e = 5 * T_S, -0.4
    p_hat = np.array([0.3, -0.4])
    x = _one_update(system, t_n, p_hat, e)
    context = system.CreateDefaultContext()
    context.SetDiscreteState(x)
    context.SetTime(t_n + T_S)
    expected = p_hat + T_S * C_GAIN * z(OMEGA * t_n) * e + ALPHA * z(OMEGA * (t_n + T_S))
    np.testing.assert_allclose(system.GetOutputPort("reference").Eval(context), expected, rtol=0, atol=1e-14)


def test_discrete_integrator_in_a_simulator_sums_the_demodulated_samples():
    """Constant e: p_hat after N samples (at t = 0, T_s, ..., (N-1) T_s) = p_hat0 + T_s C e sum_n z(omega n T_s)."""
    e, N = 0.6, 7
    builder = DiagramBuilder()
    src = builder.AddSystem(ConstantVectorSource([e]))
    integ = builder.AddSystem(_integrator())
    builder.Connect(src.get_output_port(0), integ.GetInputPort("e"))
    sim = Simulator(builder.Build())
    sim.AdvanceTo((N - 0.5) * T_S)
    ctx = integ.GetMyContextFromRoot(sim.get_context())
    expected = np.array(P_HAT0) + T_S * C_GAIN * e * sum(z(OMEGA * n * T_S) for n in range(N))
    np.testing.assert_allclose(integ.GetOutputPort("p_hat").Eval(ctx), expected, rtol=0, atol=1e-13)
    assert ctx.get_discrete_state_vector()[6] == pytest.approx((N - 1) * T_S, abs=1e-14)


# --------------------------------------------------------------------------------------------------
# 3. ObstacleDetector
# --------------------------------------------------------------------------------------------------

# Witness isolation: with the context accuracy set to 1e-8, Drake isolates a witness zero to a window of
# 0.01 * accuracy = 1e-10 s (without an accuracy the error-controlled integrator refuses witnesses
# altogether); the observed errors are ~5e-11 s, so event times are checked to 1e-9 s.
ACCURACY = 1e-8
TIME_TOL = 1e-9

WS = DiscWorkspace((0.0, 0.0), 3.0)
OBSTACLE = DiscObstacle((1.0, 0.0), 0.25, known=False)
FIELD = SourceField(q=(1.0, 1.0), position=(0.0, 0.0))
K0 = 2.0
RANGE = 0.5


def f0_of(x, y, q=(1.0, 1.0), source=(0.0, 0.0)):
    """f0 = q_x (x - x_s)^2 + q_y (y - y_s)^2, written again."""
    return q[0] * (x - source[0]) ** 2 + q[1] * (y - source[1]) ** 2


def phi_by_hand(x, y, discs, k, R=3.0):
    """phi = f0 / (f0^k + beta)^(1/k), beta = (R^2 - |p|^2) prod (|p - c_i|^2 - r_i^2) (workspace at 0)."""
    f0 = f0_of(x, y)
    beta = R * R - (x * x + y * y)
    for (cx, cy), r in discs:
        beta *= (x - cx) ** 2 + (y - cy) ** 2 - r * r
    return f0 / (f0**k + beta) ** (1.0 / k)


def _detector(obstacles=(OBSTACLE,), detection=None, initial=(), **kwargs):
    world = World(WS, tuple(obstacles))
    initial_map = ObstacleMap(WS, tuple(initial), k=K0)
    return ObstacleDetector(world, initial_map, FIELD, detection or Proximity(range=RANGE), **kwargs)


def _initialized(system, q):
    context = system.CreateDefaultContext()
    system.GetInputPort("q").FixValue(context, q)
    system.GetInputPort("f0").FixValue(context, [f0_of(*q)])
    Simulator(system, context).Initialize()
    return context


def _approach_run(system, q0, velocity, t_end):
    """A particle at constant velocity, its q and f0 fed to the detector; run to t_end."""
    builder = DiagramBuilder()
    src = builder.AddSystem(ConstantVectorSource(list(velocity)))
    plant = builder.AddSystem(ParticlePlant(q0))
    sensor = builder.AddSystem(SourceSensor(FIELD))
    det = builder.AddSystem(system)
    builder.Connect(src.get_output_port(0), plant.GetInputPort("velocity"))
    builder.Connect(plant.GetOutputPort("q"), sensor.GetInputPort("q"))
    builder.Connect(plant.GetOutputPort("q"), det.GetInputPort("q"))
    builder.Connect(sensor.GetOutputPort("f0"), det.GetInputPort("f0"))
    sim = Simulator(builder.Build())
    sim.get_mutable_context().SetAccuracy(ACCURACY)
    sim.AdvanceTo(t_end)
    return det.map_state(det.GetMyContextFromRoot(sim.get_context()))


def test_detector_declares_one_witness_per_unknown_obstacle_only():
    known = DiscObstacle((-1.5, 0.0), 0.3, known=True)
    other = DiscObstacle((0.0, 1.5), 0.2, known=False)
    system = _detector(obstacles=(OBSTACLE, known, other), initial=(known,))
    assert len(system.GetWitnessFunctions(system.CreateDefaultContext())) == 2
    lidar_system = _detector(detection=Lidar())
    assert len(lidar_system.GetWitnessFunctions(lidar_system.CreateDefaultContext())) == 0


@pytest.mark.parametrize("q0, direction", [((-0.5, 0.0), (1.0, 0.0)), ((0.0, -0.9), (0.6, 0.8))],
                         ids=["head-on", "oblique"])
def test_detector_proximity_witness_fires_at_signed_distance_equal_to_range(q0, direction):
    """pydrake binds no CalcWitnessValue, so the witness w(q) = (|q - c| - r) - range is checked through its
    zero: a particle moving at constant speed s along u is discovered at the smallest t with
    |q0 + s t u - c| = r + range (a quadratic solved here)."""
    s = 0.5
    u = np.array(direction)
    d = np.array(q0) - np.array(OBSTACLE.center)
    rr = OBSTACLE.radius + RANGE
    # |d + s t u|^2 = rr^2:  s^2 t^2 + 2 s (d.u) t + |d|^2 - rr^2 = 0, first root
    b, c = d @ u, d @ d - rr * rr
    assert c > 0  # starts out of range
    t_star = (-b - math.sqrt(b * b - c)) / s
    state = _approach_run(_detector(), q0, s * u, t_star + 0.5)
    assert state.discovered == (0,)
    (record,) = state.log
    assert record["event"] == "discovered"
    assert record["time_s"] == pytest.approx(t_star, abs=TIME_TOL)
    q_hit = np.array(record["q"])
    np.testing.assert_allclose(q_hit, np.array(q0) + s * t_star * u, rtol=0, atol=s * TIME_TOL)
    # the witness value recorded at the event, d(q) - range, has just crossed zero (non-positive)
    assert -s * TIME_TOL < record["witness_m"] <= 0.0
    assert record["witness_m"] == pytest.approx(
        math.hypot(*(q_hit - OBSTACLE.center)) - OBSTACLE.radius - RANGE, abs=1e-15)
    # Increment policy, bumpless offset at the event's q (f0 from the SourceSensor there)
    assert state.map.k == K0 + 1.0
    expected = phi_by_hand(*q_hit, [(OBSTACLE.center, OBSTACLE.radius)], K0 + 1) - phi_by_hand(*q_hit, [], K0)
    assert state.map.offset == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("policy, k_after", [(Increment(), K0 + 1.0), (Fixed(), K0), (None, K0 + 1.0)],
                         ids=["Increment", "Fixed", "default"])
def test_detector_initialization_discovers_within_range(policy, k_after):
    inflation = 0.1
    q = (0.5, 0.0)  # 0.25 m from the boundary, inside the 0.5 m range
    system = _detector(k_policy=policy, inflation=inflation)
    context = _initialized(system, q)
    m = system.GetOutputPort("obstacle_map").Eval(context)
    assert len(m.obstacles) == 1
    o = m.obstacles[0]
    assert isinstance(o, DiscObstacle) and o.known
    assert o.center == OBSTACLE.center and o.radius == pytest.approx(0.25 + 0.1, abs=1e-15)
    assert m.k == k_after and m.workspace == WS
    # bumpless: offset = phi_new(q) - phi_old(q), phi_new with the inflated disc and the new k
    phi_new = phi_by_hand(*q, [(OBSTACLE.center, 0.35)], k_after)
    phi_old = phi_by_hand(*q, [], K0)
    assert m.offset == pytest.approx(phi_new - phi_old, abs=1e-14)
    assert m.offset != 0.0
    # the same with the package's own phi_value on the two maps
    old_map = ObstacleMap(WS, (), k=K0)
    assert m.offset == pytest.approx(phi_value(m, f0_of(*q), *q) - phi_value(old_map, f0_of(*q), *q), abs=1e-15)
    s = system.map_state(context)
    assert s.discovered == (0,) and s.entries == (0,) and len(s.log) == 1 and s.history == (m,)
    assert s.log[0]["time_s"] == 0.0 and s.log[0]["k_after"] == k_after
    assert s.log[0]["witness_m"] == pytest.approx(0.25 - RANGE, abs=1e-15)


def test_detector_initialization_with_two_obstacles_in_range_telescopes_the_offset():
    a = DiscObstacle((1.0, 0.0), 0.25, known=False)
    b = DiscObstacle((0.0, 1.0), 0.25, known=False)
    q = (0.4, 0.4)  # sqrt(0.52) - 0.25 = 0.471 m from each boundary
    system = _detector(obstacles=(a, b))
    m = system.GetOutputPort("obstacle_map").Eval(_initialized(system, q))
    assert m.k == K0 + 2.0
    assert [o.center for o in m.obstacles] == [a.center, b.center]
    # offset = (phi_1 - phi_0) + (phi_2 - phi_1) = phi_2 - phi_0
    expected = phi_by_hand(*q, [(a.center, 0.25), (b.center, 0.25)], K0 + 2) - phi_by_hand(*q, [], K0)
    assert m.offset == pytest.approx(expected, abs=1e-14)


def test_detector_not_bumpless_keeps_offset_zero():
    system = _detector(bumpless=False)
    m = system.GetOutputPort("obstacle_map").Eval(_initialized(system, (0.5, 0.0)))
    assert len(m.obstacles) == 1 and m.k == K0 + 1.0 and m.offset == 0.0


def test_detector_out_of_range_discovers_nothing():
    q = (0.24, 0.0)  # 0.51 m from the boundary
    system = _detector()
    context = _initialized(system, q)
    m = system.GetOutputPort("obstacle_map").Eval(context)
    assert m == ObstacleMap(WS, (), k=K0)
    s = system.map_state(context)
    assert s.discovered == () and s.log == ()


def test_detector_state_lives_in_the_context():
    system = _detector()
    # (the pydrake ref-cycle bookkeeping in __dict__ must not be referenced from here: Drake aborts if it is)
    attributes = {k: (v, repr(v)) for k, v in vars(system).items() if not k.startswith("_pydrake")}
    other = system.CreateDefaultContext()
    system.GetInputPort("q").FixValue(other, (0.5, 0.0))
    system.GetInputPort("f0").FixValue(other, [0.25])
    discovered = _initialized(system, (0.5, 0.0))
    assert len(system.GetOutputPort("obstacle_map").Eval(discovered).obstacles) == 1
    # the other context (never initialised) and a new one still hold the initial map
    for context in (other, system.CreateDefaultContext()):
        assert system.GetOutputPort("obstacle_map").Eval(context) == ObstacleMap(WS, (), k=K0)
        assert system.map_state(context).discovered == ()
    # the system object itself did not change
    now = {k: v for k, v in vars(system).items() if not k.startswith("_pydrake")}
    assert now.keys() == attributes.keys()
    assert all(now[k] is v and repr(now[k]) == r for k, (v, r) in attributes.items())
    # a cloned context carries the discovered map (the state is copied with the Context)
    clone = discovered.Clone()
    a, b = system.map_state(clone), system.map_state(discovered)
    assert (a.map, a.discovered, a.log) == (b.map, b.discovered, b.log)


LIDAR = Lidar(beams=360, max_range=1.5, rate=10.0, noise_std=0.0, min_hits=5, fit="circle")


def _lidar_scan(q, inflation):
    system = _detector(detection=LIDAR, inflation=inflation)
    context = system.CreateDefaultContext()
    system.GetInputPort("q").FixValue(context, q)
    system.GetInputPort("f0").FixValue(context, [f0_of(*q)])
    sim = Simulator(system, context)
    sim.AdvanceTo(0.05)  # the scan at t = 0 only
    return system, context, sim


def test_detector_lidar_scan_maps_the_fitted_circle():
    """Robot 0.8 m from the boundary of the disc at (1, 0), r = 0.25, seen at bearing pi/2."""
    q = (1.0, -1.05)
    inflation = 0.05
    system, context, sim = _lidar_scan(q, inflation)
    s = system.map_state(context)
    assert len(s.log) == 1 and s.log[0]["event"] == "discovered" and s.discovered == (0,)
    (fit,) = [c.fit for c in s.clusters.clusters]
    assert isinstance(fit, DiscObstacle)
    assert math.hypot(fit.center[0] - 1.0, fit.center[1]) < 1e-6
    assert abs(fit.radius - 0.25) < 1e-6
    (o,) = s.map.obstacles
    assert abs(o.radius - (0.25 + inflation)) < 1e-6 and o.center == fit.center
    assert s.map.k == K0 + 1.0
    # the hits: every beam within asin(r / d) of the bearing pi/2 of the centre, d = 1.05
    half = math.asin(0.25 / 1.05)
    bearings = [2 * math.pi * j / 360 for j in range(360)]
    visible = sum(1 for a in bearings if abs(a - math.pi / 2) < half)
    assert s.log[0]["hits"] == visible == 27
    # bumpless offset at the scan position
    expected = phi_by_hand(*q, [(fit.center, fit.radius + inflation)], K0 + 1) - phi_by_hand(*q, [], K0)
    assert s.map.offset == pytest.approx(expected, abs=1e-9)
    # later scans from the same spot see the same hits: the map stays
    sim.AdvanceTo(0.25)
    assert len(system.map_state(context).log) == 1


def test_detector_lidar_maps_an_obstacle_straddling_bearing_zero_once():
    """The same disc seen at bearing 0 (robot at (-0.05, 0)): one obstacle, one map entry, k + 1."""
    system, context, _ = _lidar_scan((-0.05, 0.0), 0.05)
    s = system.map_state(context)
    assert len(s.map.obstacles) == 1 and s.map.k == K0 + 1.0 and len(s.log) == 1


# --------------------------------------------------------------------------------------------------
# 4. CollisionMonitor
# --------------------------------------------------------------------------------------------------

C_WS = DiscWorkspace((0.2, -0.1), 3.0)
DISC_A = DiscObstacle((1.0, 0.5), 0.3, known=True)
DISC_B = DiscObstacle((-1.0, -0.8), 0.4, known=False)
C_WORLD = World(C_WS, (DISC_A, DISC_B))


def _monitor_at(footprint, value):
    system = CollisionMonitor(C_WORLD, footprint)
    context = system.CreateDefaultContext()
    system.get_input_port(0).FixValue(context, value)
    return system, context


@pytest.mark.parametrize("footprint", [None, Point()], ids=["None", "Point"])
def test_monitor_point_witnesses_are_the_betas(footprint):
    q = (0.3, 0.7)
    system, context = _monitor_at(footprint, q)
    assert system.get_input_port(0).get_name() == "q"
    assert len(system.GetWitnessFunctions(context)) == 3  # the wall and two obstacles, known or not
    x, y = q
    wall = 3.0**2 - ((x - 0.2) ** 2 + (y + 0.1) ** 2)
    a = (x - 1.0) ** 2 + (y - 0.5) ** 2 - 0.3**2
    b = (x + 1.0) ** 2 + (y + 0.8) ** 2 - 0.4**2
    assert system.clearance(context, C_WS) == pytest.approx(wall, abs=1e-14)
    assert system.clearance(context, DISC_A) == pytest.approx(a, abs=1e-14)
    assert system.clearance(context, DISC_B) == pytest.approx(b, abs=1e-14)


def test_monitor_circle_witnesses_are_distances_minus_radius():
    pose = (0.3, 0.7, 1.1)
    system, context = _monitor_at(Circle(radius=0.15), pose)
    assert system.get_input_port(0).get_name() == "pose"
    assert system.clearance(context, C_WS) == pytest.approx(3.0 - math.hypot(0.1, 0.8) - 0.15, abs=1e-14)
    assert system.clearance(context, DISC_A) == pytest.approx(math.hypot(0.7, 0.2) - 0.3 - 0.15, abs=1e-14)
    assert system.clearance(context, DISC_B) == pytest.approx(math.hypot(1.3, 1.5) - 0.4 - 0.15, abs=1e-14)


def test_monitor_rectangle_witnesses_at_heading_zero():
    """A 0.8 x 0.4 rectangle centred at (0, 0), heading 0: corners (+-0.4, +-0.2)."""
    system, context = _monitor_at(Rectangle(length=0.8, width=0.4), (0.0, 0.0, 0.0))
    # disc A at (1.0, 0.5): nearest point of the rectangle is the corner (0.4, 0.2)
    assert system.clearance(context, DISC_A) == pytest.approx(math.hypot(0.6, 0.3) - 0.3, abs=1e-14)
    # disc B at (-1.0, -0.8): nearest corner (-0.4, -0.2)
    assert system.clearance(context, DISC_B) == pytest.approx(math.hypot(0.6, 0.6) - 0.4, abs=1e-14)
    # wall centred at (0.2, -0.1): the farthest corner is (-0.4, 0.2), at hypot(0.6, 0.3) from the centre
    assert system.clearance(context, C_WS) == pytest.approx(3.0 - math.hypot(0.6, 0.3), abs=1e-14)


def test_monitor_rectangle_witnesses_facing_a_disc_and_turned():
    # the disc centre straight ahead of the front face: clearance = (1.0 - 0.4) - 0.3
    system, context = _monitor_at(Rectangle(length=0.8, width=0.4), (0.0, 0.5, 0.0))
    assert system.clearance(context, DISC_A) == pytest.approx(1.0 - 0.4 - 0.3, abs=1e-14)
    # turned by pi/2 the same disc faces the long side: half-width 0.2 along x
    system.get_input_port(0).FixValue(context, (0.0, 0.5, math.pi / 2))
    assert system.clearance(context, DISC_A) == pytest.approx(1.0 - 0.2 - 0.3, abs=1e-14)
    # and the wall's farthest corner is now (0 -+ 0.2, 0.5 + 0.4) -> (-0.2, 0.9) from (0.2, -0.1)
    assert system.clearance(context, C_WS) == pytest.approx(3.0 - math.hypot(0.4, 1.0), abs=1e-14)


def _collision_run(q0, velocity, t_end, rectangle=None):
    builder = DiagramBuilder()
    src = builder.AddSystem(ConstantVectorSource(list(velocity)))
    plant = builder.AddSystem(ParticlePlant(q0))
    builder.Connect(src.get_output_port(0), plant.GetInputPort("velocity"))
    monitor = builder.AddSystem(CollisionMonitor(C_WORLD, rectangle))
    if rectangle is None:
        builder.Connect(plant.GetOutputPort("q"), monitor.GetInputPort("q"))
    else:  # pose = (q, theta = 0)
        mux = builder.AddSystem(Multiplexer([2, 1]))
        heading = builder.AddSystem(ConstantVectorSource([0.0]))
        builder.Connect(plant.GetOutputPort("q"), mux.get_input_port(0))
        builder.Connect(heading.get_output_port(0), mux.get_input_port(1))
        builder.Connect(mux.get_output_port(0), monitor.GetInputPort("pose"))
    sim = Simulator(builder.Build())
    sim.get_mutable_context().SetAccuracy(ACCURACY)
    status = sim.AdvanceTo(t_end)
    q_end = plant.GetOutputPort("q").Eval(plant.GetMyContextFromRoot(sim.get_context()))
    return status, q_end


def test_monitor_stops_a_particle_at_the_contact_time():
    # from (-0.5, 0.5) at 0.4 m/s along +x, the boundary of disc A (x = 1.0 - 0.3) at t = 1.2 / 0.4 = 3 s
    status, q_end = _collision_run((-0.5, 0.5), (0.4, 0.0), 10.0)
    assert status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition
    assert "obstacle 0" in status.message()
    assert status.return_time() == pytest.approx(3.0, abs=TIME_TOL)
    assert q_end[0] == pytest.approx(0.7, abs=0.4 * TIME_TOL) and q_end[1] == 0.5


def test_monitor_stops_a_particle_at_the_wall():
    # from the wall's centre (0.2, -0.1) at 0.5 m/s along -y: the wall at distance R = 3 after 6 s
    status, _ = _collision_run((0.2, -0.1), (0.0, -0.5), 10.0)
    assert status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition
    assert "the wall" in status.message()
    assert status.return_time() == pytest.approx(6.0, abs=TIME_TOL)


def test_monitor_stops_a_rectangle_at_its_front_face_contact():
    # front face at x + 0.4 meets disc A's boundary x = 0.7 on the line y = 0.5: from x = -0.5, t = 0.8 / 0.4
    status, _ = _collision_run((-0.5, 0.5), (0.4, 0.0), 10.0, rectangle=Rectangle(length=0.8, width=0.4))
    assert status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition
    assert "obstacle 0" in status.message()
    assert status.return_time() == pytest.approx(2.0, abs=TIME_TOL)


def test_monitor_lets_a_free_run_reach_its_end():
    # moving away from everything slowly: no witness crosses zero before t = 1
    status, _ = _collision_run((0.2, -0.1), (0.0, 0.1), 1.0)
    assert status.reason() == SimulatorStatus.ReturnReason.kReachedBoundaryTime
    assert status.return_time() == 1.0
