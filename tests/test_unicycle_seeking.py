"""The unicycle forward-speed seekers (!ForwardSpeed: Zhang et al. 2007; !NewtonForwardSpeed: Todorovski and
Krstic 2025): their averaged model in rotating coordinates against the Floquet exponents of the true loop,
the Newton rate's independence of the Hessian, Todorovski-Krstic's simulation reproduced (d -> 1 / H), the
compiled path against the modular one, and the refusals."""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.systems.analysis import SimulatorConfig

from navesc_drake import load_scenario, parse_scenario, simulate
from navesc_drake.analysis.unicycle_seeking import (reproduction, seeker_floquet, seeker_prediction,
                                                    settling_time, with_curvature)
from navesc_drake.config.esc import NewtonForwardSpeed
from navesc_drake.errors import ScenarioError
from navesc_drake.model.unicycle_seeking import (averaged_eigenvalues, averaged_matrix, averaged_rate,
                                                 forward_speed, lag_factors, newton_d_rate, newton_d_star)
from navesc_drake.systems.esc.forward_speed_seeker import ForwardSpeedSeeker
from navesc_drake.systems.esc.newton_forward_speed_seeker import NewtonForwardSpeedSeeker

TIGHT = SimulatorConfig(integration_scheme="runge_kutta5", accuracy=1e-9, max_step_size=0.002)
TK = dict(omega=15.0, alpha=2.0 * 15.0 ** (0.61 - 1.0), C=-(15.0 ** 0.39))  # the paper's omega, alpha~ / omega, c


def test_the_averaged_eigenvalues_are_those_of_the_turning_frames_matrix():
    for k, w0 in ((1.0, 1.0), (0.01, 1.0), (5.0, 1.0), (0.3, 2.0)):
        lam = sorted(np.linalg.eigvals(np.array(averaged_matrix(k, w0))), key=lambda z: (z.imag, z.real))
        ours = sorted(averaged_eigenvalues(k, w0), key=lambda z: (z.imag, z.real))
        np.testing.assert_allclose(lam, ours, atol=1e-12)
        assert sum(ours).real == pytest.approx(-k)  # trace -k: the real part -k / 2 while k < 2 omega0
        assert (ours[0] * ours[1]).real == pytest.approx(w0 * w0)


def test_the_tk_gains_give_the_rate_alpha_over_four_for_newton_and_alpha_h_over_four_for_the_gradient():
    """c alpha~ / omega = alpha (p cancels): Newton's real part -alpha / 4 = -0.5 whatever H; the gradient's
    -alpha H / 4 (ideal unicycle, no washout: kappa = 1)."""
    for H in (0.01, 1.0, 1.9):  # k = H < 2 omega0: complex pair
        newton = averaged_rate(TK["C"], TK["alpha"], H, TK["omega"], 0.0, 0.0, newton=True)
        gradient = averaged_rate(TK["C"], TK["alpha"], H, TK["omega"], 0.0, 0.0)
        assert averaged_eigenvalues(newton, 1.0)[0].real == pytest.approx(-2.0 / 4.0)
        assert averaged_eigenvalues(gradient, 1.0)[0].real == pytest.approx(-2.0 * H / 4.0)
    k = averaged_rate(TK["C"], TK["alpha"], 7.0, TK["omega"], 0.0, 0.0)  # k = 7 > 2 omega0: overdamped,
    slow = max(averaged_eigenvalues(k, 1.0), key=lambda z: z.real)  # the slow rate falls as omega0^2 / k
    assert slow.imag == 0.0 and slow.real == pytest.approx(-3.5 + math.sqrt(3.5**2 - 1.0))
    assert lag_factors(15.0, 0.0, 0.0) == pytest.approx((1.0, 1.0))
    k1, k2 = lag_factors(15.0, 0.5, 0.05)  # a lag of 0.05 s: cos of the phase over the gain's square
    assert k1 == pytest.approx((1.0 / (1 + 0.75j) * 15j / (15j + 0.5)).real)
    assert newton_d_star(0.01, 15.0, 0.0) == pytest.approx(100.0)


def test_the_hessian_estimate_averages_to_h_over_the_fast_period():
    """For J = (H / 2) x^2 along a lag-free dither x = (a / omega) sin(omega t), the averaged d' at d is
    omega_d d (1 - d H) (C < 0, minimising): the d equation's demodulation recovers H exactly."""
    omega, a, H, d = 15.0, 10.4, 0.37, 2.0
    t = np.linspace(0.0, 2 * math.pi / omega, 4001)[:-1]
    J = 0.5 * H * ((a / omega) * np.sin(omega * t)) ** 2
    e = J - J.mean()  # the washed-out measurement (h -> 0)
    rate = np.mean([newton_d_rate(0.3, d, ei, a, omega, ti, -1.0) for ei, ti in zip(e, t)])
    assert rate == pytest.approx(0.3 * d * (1 - d * H), rel=1e-9)
    assert forward_speed(-1.0, 1.0, 0.0, a, omega, 0.0) == pytest.approx(a)


def test_the_seekers_are_scalar_generic():
    from pydrake.autodiffutils import AutoDiffXd
    from pydrake.symbolic import Expression

    from navesc_drake.systems.esc.turn_rate_seeker import TurnRateSeeker

    for system in (ForwardSpeedSeeker(15.0, 0.69, -2.9, 1.0, 0.05), TurnRateSeeker(5.0, 0.2, -50.0, 0.06),
                   NewtonForwardSpeedSeeker(15.0, 0.69, -2.9, 1.0, 0.3, 7.0, 0.05)):
        def values(s, convert, as_float):
            c = s.CreateDefaultContext()
            c.SetTime(convert(0.37))
            if c.num_continuous_states():
                c.SetContinuousState([convert(7.5)])
            s.get_input_port(0).FixValue(c, [convert(0.21)])
            s.get_input_port(1).FixValue(c, [convert(v) for v in (0.4, -0.3, 0.9)])
            out = [s.get_output_port(j).Eval(c) for j in range(s.num_output_ports())]
            if c.num_continuous_states():
                out.append(s.EvalTimeDerivatives(c).CopyToVector())
            return np.concatenate([[as_float(v) for v in o] for o in out])

        expected = values(system, float, float)
        assert np.abs(values(system.ToAutoDiffXd(), AutoDiffXd, lambda v: v.value()) - expected).max() < 1e-14
        assert np.abs(values(system.ToSymbolic(), Expression, lambda v: v.Evaluate()) - expected).max() < 1e-14


SCENARIO = """
name: s
world: {workspace: {center: [0.0, 0.0], radius: 20.0}, obstacles: []}
source: {q: [0.005, 0.005], position: [1.0, -1.0]}
esc: {omega: 15.0, alpha: 0.69, C: -2.9, h: 0.5, loop: LOOP}
start: [4.0, -4.0]
robot: ROBOT
"""


@pytest.mark.parametrize("loop", ["!ForwardSpeed {}", "!NewtonForwardSpeed {}", "!TurnRate {}"])
@pytest.mark.parametrize("robot", ["!Particle {}", "!Omni {}"])
def test_a_seeker_refuses_a_robot_that_is_no_unicycle_in_one_line(loop, robot):
    with pytest.raises(ScenarioError) as err:
        parse_scenario(SCENARIO.replace("LOOP", loop).replace("ROBOT", robot), "s.yaml")
    message = str(err.value)
    assert "\n" not in message and "s.yaml" in message
    assert f"esc.loop: !{loop[1:].split()[0]} commands a unicycle's forward speed and turn rate (robot: !Unicycle" in message


@pytest.mark.parametrize("loop, expected", [
    ("!ForwardSpeed {omega0: 0.0}", "esc.loop.omega0: must be a positive finite turn rate"),
    ("!ForwardSpeed {measure: psi}", "esc.loop.measure: must be one of phi, f0"),
    ("!NewtonForwardSpeed {omega_d: -1.0}", "esc.loop.omega_d: must be a positive finite number"),
    ("!NewtonForwardSpeed {d0: .nan}", "esc.loop.d0: must be a positive finite number"),
    ("!TurnRate {speed: 0.0}", "esc.loop.speed: must be a positive finite number"),
    ("!TurnRate {amplitude: -0.1}", "esc.loop.amplitude: must be a positive finite number"),
])
def test_bad_seeker_values_are_one_line(loop, expected):
    with pytest.raises(ScenarioError, match=expected) as err:
        parse_scenario(SCENARIO.replace("LOOP", loop).replace("ROBOT", "!Unicycle {}"), "s.yaml")
    assert "\n" not in str(err.value)


def test_the_seekers_load_from_yaml_with_the_axle_at_the_start():
    sc = parse_scenario(SCENARIO.replace("LOOP", "!NewtonForwardSpeed {omega_d: 0.3, measure: f0}")
                        .replace("ROBOT", "!Unicycle {sensor_offset: 0.0}"), "s.yaml")
    assert isinstance(sc.esc.loop, NewtonForwardSpeed) and sc.esc.loop.measure == "f0"
    assert sc.esc.loop_period() == pytest.approx(2 * math.pi)  # omega / omega0 = 15: 2 pi / omega0
    r = simulate(sc, 0.05)
    np.testing.assert_allclose(r.pose[0], [4.0, -4.0, 0.0], atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["unicycle_tk_newton", "unicycle_tk_gradient"])
def test_fast_and_modular_agree(name):
    sc = dataclasses.replace(load_scenario(name), simulator=TIGHT)
    fast, modular = simulate(sc, 1.0), simulate(sc, 1.0, implementation="modular")
    assert fast.summary["run"]["implementation"] == "fast" and "fallback" not in fast.summary["run"]
    for a, b in ((fast.q, modular.q), (fast.p_hat, modular.p_hat), (fast.pose, modular.pose)):
        assert np.abs(a - b).max() < 1e-6


def _check_against_floquet(sc):
    pred = seeker_prediction(sc)
    floquet = seeker_floquet(sc, steps_per_period=4000)
    assert floquet.newton_residuals[-1] < 1e-8
    pair = floquet.matching(pred.eigenvalues, sc.esc.loop.omega0)
    for lam, mu in zip(pred.eigenvalues, pair):
        assert mu.real == pytest.approx(lam.real, rel=0.1)
        gap = (mu.imag - lam.imag + 0.5) % 1.0 - 0.5  # the period 2 pi / omega0 aliases Im modulo omega0 = 1
        assert abs(gap) < 0.1 * abs(lam)
    return pred, floquet


@pytest.mark.slow
@pytest.mark.parametrize("H", [0.01, 1.0])
def test_the_averaged_eigenvalues_are_the_floquet_exponents_and_newtons_do_not_depend_on_h(H):
    """The Newton pair's real part -0.5 at H = 0.01 and at H = 1 (within 10 %), the gradient's -H / 2;
    the d filter's exponent -omega_d beside them."""
    newton = with_curvature(load_scenario("unicycle_tk_newton"), H)
    gradient = with_curvature(load_scenario("unicycle_tk_gradient"), H)
    pred_n, fl_n = _check_against_floquet(newton)
    pred_g, fl_g = _check_against_floquet(gradient)
    newton_rate = fl_n.matching(pred_n.eigenvalues, 1.0)[0].real
    gradient_rate = fl_g.matching(pred_g.eigenvalues, 1.0)[0].real
    assert newton_rate == pytest.approx(-0.5, rel=0.1)
    assert gradient_rate == pytest.approx(-0.5 * H, rel=0.1)
    assert fl_n.matching([-0.3 + 0j], 1.0)[0].real == pytest.approx(-0.3, rel=0.1)  # d's filter
    d_orbit = fl_n.orbit_initial_state[fl_n.state_names.index("d")]
    assert d_orbit * H == pytest.approx(1.0, rel=0.05)


@pytest.mark.slow
def test_todorovski_krstic_reproduced():
    """d(t) settles within 5 % of 1 / H = 100; the Newton seeker's centre is within 0.01 m at 60 s, the
    gradient seeker's still 3 m away; at H = 1 (from d(0) = 0.01) the Newton run is the same run."""
    runs = reproduction(load_scenario("unicycle_tk_newton"), load_scenario("unicycle_tk_gradient"),
                        curvatures=(0.01, 1.0))
    newton, gradient = runs[("newton", 0.01)], runs[("gradient", 0.01)]
    t, d = newton["record"]["t"], newton["record"]["d"]
    assert newton["d_settling_s"] < 40.0
    assert np.all(np.abs(d[t >= 40.0] - 100.0) < 5.0)
    assert newton["distance_at"][60.0] < 0.01 < 2.0 < gradient["distance_at"][60.0] < gradient["distance_at"][20.0]
    np.testing.assert_allclose(runs[("newton", 1.0)]["distance"], newton["distance"], atol=1e-9)
    assert runs[("gradient", 1.0)]["distance_at"][20.0] < 0.01  # the gradient seeker's rate grows with H
    assert settling_time(np.arange(4.0), [0.0, 1.0, 1.0, 1.0], 1.0) == 1.0
    assert math.isinf(settling_time(np.arange(3.0), [1.0, 1.0, 0.0], 1.0))


@pytest.mark.slow
def test_the_turtlebots_averaged_eigenvalues_with_wheel_lag_and_turning_dither_are_the_floquet_exponents():
    """turtlebot_known_zhang at its source: phi's Hessian, omega = 4 (rho = 16 / 15), the wheels' 0.05 s lag
    (kappa1 = 0.97): the averaged real part within 10 % of the true loop's (measured 4 %)."""
    pred, floquet = _check_against_floquet(load_scenario("turtlebot_known_zhang"))
    assert pred.ring_radius == 0.0 and 0.0 < pred.k < 2.0  # the sensor on the axle: no ring; a complex pair


@pytest.mark.slow
def test_the_turtlebot_reaches_the_source_with_the_forward_speed_seeker_within_its_limits():
    sc = load_scenario("turtlebot_known_zhang")
    r = simulate(sc)
    s = r.summary
    assert s["run"]["implementation"] == "fast" and "fallback" not in s["run"]
    assert s["status"] == "completed" and s["reached"] and not s["collided"] and s["min_clearance_m"] > 0.5
    assert s["final_error_m"] < 0.01 and s["time_to_reach_s"] < 350.0
    robot, d = s["robot"], sc.robot.drive()
    tol = robot["limits_tolerance_rel"]
    assert robot["limits_respected"] and np.abs(r.wheel_speeds).max() <= d.max_wheel_speed * (1 + tol)
    assert robot["max_wheel_speed_rad_s"] > 0.99 * d.max_wheel_speed  # the seeker's peaks are saturated
    v, om = d.twist(r.wheel_speeds[:, 0], r.wheel_speeds[:, 1])
    assert np.abs(v).max() <= 0.22 * (1 + tol) and np.abs(om).max() <= 2.84


@pytest.mark.slow
def test_navesc_linearize_prints_the_seekers_averaged_eigenvalues_beside_the_floquet_exponents(capsys):
    import json

    from navesc_drake.app.cli import main

    assert main(["linearize", "unicycle_tk_gradient", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    (avg_re, avg_im), _ = data["averaged_eigenvalues"]
    (fl_re, fl_im), _ = data["floquet_matching_averaged"]
    assert avg_re == pytest.approx(-0.005, rel=0.01) and fl_re == pytest.approx(avg_re, rel=1e-3)
    assert data["d_star"] == 1.0 and data["ring_radius_m"] == 0.0 and data["shooting_residuals"][-1] < 1e-8


# -- the angular-velocity seeker (Cochran, Krstic 2009): a ring ------------------------------------------------

def test_the_rings_radius_has_its_closed_form_and_grows_as_the_gain_falls():
    from scipy.special import j0

    from navesc_drake.model.unicycle_seeking import angular_ring_radius, effective_offset

    # lag-free, no washout: R_eff = s, rho^2 = V J0(a) / (|C| a s H / 2)
    assert effective_offset(0.08, 0.06, 5.0, 0.0, 0.0) == pytest.approx(0.08)
    rho = angular_ring_radius(-50.0, 0.06, 0.2, 2.0, 5.0, 0.0, 0.08)
    assert rho == pytest.approx(math.sqrt(0.06 * j0(0.2) / (50.0 * 0.2 * 0.08 * 2.0 / 2.0)))
    assert angular_ring_radius(-12.5, 0.06, 0.2, 2.0, 5.0, 0.0, 0.08) == pytest.approx(2.0 * rho)
    assert math.isinf(angular_ring_radius(50.0, 0.06, 0.2, 2.0, 5.0, 0.0, 0.08))  # C > 0 climbs: no ring


def _averaged_ring_field(state, C, V, a, H, omega, h, s, tau):
    """The averaged turn-rate loop in (rho, beta, nu), written out here from its derivation: the heading's
    oscillation Theta = G_tau (a - j C xi_s / omega) (xi_s = J_s - nu), the lever (s - j V / omega) G_tau G_h, and
    the demodulation's mean -(C / 2) Im[...]."""
    from scipy.special import j0

    rho, beta, nu = state
    g_tau, g_h = 1.0 / (1.0 + 1j * omega * tau), 1j * omega / (1j * omega + h)
    v_bar, s_bar = V * j0(a * abs(g_tau)), s * j0(a * abs(g_tau))
    xi = H / 2.0 * (rho**2 + s_bar**2 + 2.0 * rho * s_bar * math.cos(beta)) - nu
    n_grad = -H * rho * math.sin(beta)  # grad J . n
    heading = (a - 1j * C * xi / omega) * g_tau  # the heading's complex amplitude, over -j
    turn = -(C / 2.0) * (n_grad * (s - 1j * V / omega) * g_h * (-1j) * heading).imag
    return np.array([v_bar * math.cos(beta), turn - v_bar * math.sin(beta) / rho, h * xi])


@pytest.mark.parametrize("omega,tau,h,C,s", [(5.0, 0.05, 0.5, -50.0, 0.08), (5.0, 0.0, 0.5, -50.0, 0.08),
                                             (10.0, 0.02, 1.0, -80.0, 0.05)])
def test_the_rings_averaged_matrix_is_the_jacobian_of_the_averaged_loop(omega, tau, h, C, s):
    """angular_ring_matrix is the central-difference Jacobian of the averaged field above at its ring, which
    is an equilibrium of it (rho*, beta = pi / 2, nu = J_s)."""
    from scipy.special import j0

    from navesc_drake.model.unicycle_seeking import angular_ring_matrix, angular_ring_radius

    V, a, H = 0.06, 0.2, 2.0
    rho = angular_ring_radius(C, V, a, H, omega, h, s, tau)
    s_bar = s * j0(a / math.hypot(1.0, omega * tau))
    x0 = np.array([rho, math.pi / 2.0, H / 2.0 * (rho**2 + s_bar**2)])
    f = lambda x: _averaged_ring_field(x, C, V, a, H, omega, h, s, tau)  # noqa: E731
    assert np.abs(f(x0)).max() < 1e-12
    step = 1e-6
    jac = np.column_stack([(f(x0 + step * e) - f(x0 - step * e)) / (2 * step) for e in np.eye(3)])
    assert np.allclose(angular_ring_matrix(C, V, a, H, omega, h, s, tau), jac, rtol=1e-6, atol=1e-8)


def test_with_no_cross_lever_the_ring_is_neutral_and_the_washout_decouples():
    """I_eff = Im[(s - j V / omega) G_h] = 0 at s = (V / omega) Re G_h / Im G_h (lag-free): no coupling, so the
    eigenvalues are the first order's +-j sqrt(2 K V_bar) and the washout's -h."""
    from scipy.special import j0

    from navesc_drake.model.unicycle_seeking import angular_ring_matrix, angular_ring_radius, lever

    V, a, H, omega, h, C = 0.06, 0.2, 2.0, 5.0, 0.5, -50.0
    g_h = 1j * omega / (1j * omega + h)
    s = (V / omega) * g_h.real / g_h.imag
    assert abs(lever(s, V, omega, h, 0.0).imag) < 1e-15
    rho = angular_ring_radius(C, V, a, H, omega, h, s, 0.0)
    lam = sorted(np.linalg.eigvals(np.array(angular_ring_matrix(C, V, a, H, omega, h, s, 0.0))), key=lambda z: z.imag)
    w = math.sqrt(2.0) * V * j0(a) / rho
    assert np.allclose(lam, [-1j * w, -h, 1j * w], atol=1e-12)


@pytest.mark.slow
def test_the_turtlebot_circles_the_source_on_the_predicted_ring():
    """turtlebot_ring: the axle's mean on a ring of 0.284 m about the source, predicted 0.282 m; the
    true loop's orbit there (by shooting) 0.286 m; the ring attracts (the Floquet pair's real part < 0)."""
    from navesc_drake.analysis.unicycle_seeking import measured_ring, ring_floquet, ring_prediction

    sc = load_scenario("turtlebot_ring")
    pred = ring_prediction(sc)
    r = simulate(sc)
    assert r.summary["run"]["implementation"] == "fast" and r.summary["robot"]["limits_respected"]
    radius, wobble = measured_ring(r.t, r.p_hat, sc.source.position, 150.0)
    assert radius == pytest.approx(pred.radius, rel=0.05) and wobble < 0.1 * radius
    floquet = ring_floquet(sc)
    assert floquet.newton_residuals[-1] < 1e-9
    x, y = (floquet.orbit_initial_state[floquet.state_names.index(a)] for a in "xy")
    assert math.hypot(x, y) == pytest.approx(pred.radius, rel=0.05)
    # the averaged ring's damped pair and washout mode against the Floquet exponents (measured 9.0 % and 7.0 % of the averaged)
    for lam, mu in zip(pred.eigenvalues, floquet.matching(pred.eigenvalues, 5.0)):
        assert abs(mu - lam) < 0.1 * abs(lam) and mu.real < 0


@pytest.mark.slow
@pytest.mark.parametrize("omega,tau,h,C,s", [(10.0, 0.05, 0.5, -50.0, 0.08), (5.0, 0.05, 0.5, -25.0, 0.08),
                                             (5.0, 0.05, 0.5, -50.0, 0.15), (8.0, 0.02, 1.0, -80.0, 0.05)])
def test_the_rings_averaged_eigenvalues_are_the_floquet_exponents_off_the_bundled_settings(omega, tau, h, C, s):
    """Other frequencies, lags, washouts, gains and levers (the wheels unbounded): every averaged eigenvalue
    within 10 % of its Floquet exponent (measured at most 6.7 %)."""
    from navesc_drake.analysis.unicycle_seeking import ring_floquet, ring_prediction

    sc = load_scenario("turtlebot_ring")
    sc = dataclasses.replace(sc, esc=dataclasses.replace(sc.esc, omega=omega, h=h, C=C),
                             robot=dataclasses.replace(sc.robot, time_constant=tau, sensor_offset=s, max_speed=100.0,
                                                       max_turn_rate=1000.0))
    pred = ring_prediction(sc)
    fl = ring_floquet(sc)
    assert fl.newton_residuals[-1] < 1e-9
    for lam, mu in zip(pred.eigenvalues, fl.matching(pred.eigenvalues, omega)):
        assert abs(mu - lam) < 0.1 * abs(lam)


@pytest.mark.slow
def test_the_rings_averaged_eigenvalues_are_the_floquet_exponents_for_an_ideal_unicycle():
    """At omega = 20 with lag-free wheels the first order's neutral pair +-j sqrt(2) V_bar / rho* is within 10 %
    of the true loop's (measured 0.8 %), and the averaged loop with the washout's coupling gives the pair's
    small damping too: -0.0026 +- 0.3087j against -0.0024 +- 0.3087j, the washout's mode -0.4986 against -0.4975."""
    from navesc_drake.analysis.unicycle_seeking import ring_floquet, ring_prediction

    sc = load_scenario("turtlebot_ring")
    sc = dataclasses.replace(sc, esc=dataclasses.replace(sc.esc, omega=20.0),
                             robot=dataclasses.replace(sc.robot, time_constant=0.001, max_speed=100.0,
                                                       max_turn_rate=1000.0))
    pred = ring_prediction(sc)
    fl = ring_floquet(sc)
    first_order = (1j * pred.frequency, -1j * pred.frequency)
    for lam, mu in zip(first_order, fl.matching(first_order, 20.0)):
        assert abs(mu - lam) < 0.1 * abs(lam)
    for lam, mu in zip(pred.eigenvalues, fl.matching(pred.eigenvalues, 20.0)):
        assert abs(mu - lam) < 0.02 * abs(lam)


@pytest.mark.slow
def test_the_turn_rate_seeker_is_the_same_on_both_paths():
    sc = dataclasses.replace(load_scenario("turtlebot_ring"), simulator=TIGHT)
    fast, modular = simulate(sc, 2.0), simulate(sc, 2.0, implementation="modular")
    assert fast.summary["run"]["implementation"] == "fast" and "fallback" not in fast.summary["run"]
    for a, b in ((fast.q, modular.q), (fast.p_hat, modular.p_hat), (fast.pose, modular.pose)):
        assert np.abs(a - b).max() < 1e-6


@pytest.mark.slow
def test_the_turtlebot_ends_on_the_predicted_ring_in_the_known_world():
    """turtlebot_known_cochran: through phi of the known map, no collision, the wheels within their limit,
    the axle's mean on a ring of 0.295 m about the source against the averaged 0.293 m (phi's curvature)."""
    from navesc_drake.analysis.unicycle_seeking import measured_ring, ring_prediction

    sc = load_scenario("turtlebot_known_cochran")
    r = simulate(sc)
    s = r.summary
    assert s["run"]["implementation"] == "fast" and s["reached"] and not s["collided"] and s["min_clearance_m"] > 0.5
    assert s["robot"]["limits_respected"] and s["robot"]["max_turn_rate_rad_s"] <= 2.84
    radius, wobble = measured_ring(r.t, r.p_hat, sc.source.position, 450.0)
    assert radius == pytest.approx(ring_prediction(sc).radius, rel=0.05) and wobble < 0.1 * radius
