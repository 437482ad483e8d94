"""The averaged model beside the true loop, and its linearisation at the source."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from navesc_drake.model.averaging import averaged_gain
from navesc_drake.systems import AveragedModel
from navesc_drake.analysis.linearization import linearize_averaged
from navesc_drake.model.navigation import grad_phi_at
from navesc_drake.sim.simulation import simulate_side_by_side


@pytest.fixture(scope="module")
def side_by_side(static_scenario):
    return simulate_side_by_side(static_scenario, duration=40.0)


@pytest.mark.slow
def test_true_loop_stays_within_1cm_of_the_averaged_model(side_by_side):
    r = side_by_side
    assert r.t[-1] == pytest.approx(40.0)
    assert r.deviation.max() <= 0.01
    assert r.summary["averaged_model"]["max_deviation_m"] == pytest.approx(r.deviation.max())
    # ... and both moved: the comparison is not between two points standing still
    assert np.hypot(*(r.p_av[-1] - r.p_av[0])) > 0.5


def test_averaged_model_matches_an_independent_integration(static_scenario, side_by_side):
    """p_av' = K [I + (h/omega) J] grad phi, integrated here with scipy from the package's grad phi."""
    e = static_scenario.esc
    # the appendix's coefficient is in tau = omega t (with -C, C > 0); in real time it is multiplied by omega
    K = -(-e.C) * e.alpha * e.omega / (2 * (e.h**2 + e.omega**2)) * e.omega
    assert averaged_gain(e.omega, e.alpha, e.C, e.h) == pytest.approx(K, rel=1e-15)
    M = K * (np.eye(2) + e.h / e.omega * np.array([[0, 1], [-1, 0]]))
    m, f = static_scenario.make_obstacle_map(), static_scenario.make_source_field()
    sol = solve_ivp(lambda t, p: M @ np.array(grad_phi_at(m, f, p[0], p[1])), (0, 40.0), static_scenario.start,
                    method="DOP853", rtol=1e-11, atol=1e-13, t_eval=side_by_side.t)
    assert np.abs(sol.y.T - side_by_side.p_av).max() < 1e-5


def test_the_skew_term_rotates_the_flow(static_scenario):
    """The averaged velocity makes the angle atan(h/omega) with -grad phi (C < 0 descends)."""
    e = static_scenario.esc
    sys = AveragedModel(e.omega, e.alpha, e.C, e.h)
    ctx = sys.CreateDefaultContext()
    g = np.array([0.3, -0.4])
    sys.get_input_port(0).FixValue(ctx, g)
    v = sys.EvalTimeDerivatives(ctx).CopyToVector()
    cos = np.dot(v, -g) / (np.linalg.norm(v) * np.linalg.norm(g))
    assert np.arccos(cos) == pytest.approx(np.arctan(e.h / e.omega), rel=1e-12)
    assert np.linalg.norm(v) == pytest.approx(abs(sys.gain) * np.hypot(1, e.h / e.omega) * 0.5, rel=1e-12)


@pytest.mark.parametrize("name", ["particle_static", "particle_moving"])
def test_linearize_matches_the_closed_form(name):
    from navesc_drake import load_scenario

    sc = load_scenario(name)
    lin = linearize_averaged(sc)
    assert lin.relative_error < 1e-8
    e = sc.esc
    m = sc.make_obstacle_map()
    K = averaged_gain(e.omega, e.alpha, e.C, e.h)
    lam = 2 * K * sc.source.q[0] * m.beta(*lin.source) ** (-1 / m.k)
    expected = np.sort_complex(np.array([lam * (1 - 1j * e.h / e.omega), lam * (1 + 1j * e.h / e.omega)]))
    np.testing.assert_allclose(np.sort_complex(lin.eigenvalues), expected, rtol=1e-8)
    assert np.all(lin.eigenvalues.real < 0)  # the source is a stable focus of the averaged flow
