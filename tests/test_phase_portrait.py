"""The averaged field's equilibria: the critical points of phi (a minimum at the source, a saddle per obstacle)."""

import numpy as np
import pytest

from navesc_drake import load_scenario
from navesc_drake.analysis.phase_portrait import averaged_field, critical_points
from navesc_drake.model.averaging import averaged_matrix
from navesc_drake.model.navigation import grad_phi_at


@pytest.fixture(scope="module")
def points():
    return critical_points(load_scenario("particle_static"))


def test_one_minimum_at_the_source_with_the_closed_form_hessian(points):
    sc = load_scenario("particle_static")
    minima = [c for c in points if c.kind == "minimum"]
    assert len(minima) == 1 and np.hypot(*minima[0].point) < 1e-9
    m = sc.make_obstacle_map()
    expected = m.beta(0.0, 0.0) ** (-1.0 / m.k) * 2.0  # grad^2 phi(p*) = beta(p*)^(-1/k) diag(2 q_x, 2 q_y)
    assert minima[0].hessian_eigenvalues == pytest.approx((expected, expected), rel=1e-6)


def test_one_saddle_behind_each_obstacle(points):
    """Morse theory on a disc with five holes: minima - saddles = 1 - 5, so one minimum means five saddles;
    each lies on its obstacle's far side from the source, where the source's pull and the obstacle's push
    balance."""
    sc = load_scenario("particle_static")
    saddles = [np.array(c.point) for c in points if c.kind == "saddle"]
    assert len(saddles) == 5 and not [c for c in points if c.kind == "maximum"]
    centres = [np.array(o.center) for o in sc.world.obstacles]
    nearest = sorted(int(np.argmin([np.hypot(*(s - c)) for c in centres])) for s in saddles)
    assert nearest == [0, 1, 2, 3, 4]
    for s in saddles:
        c = min(centres, key=lambda c: np.hypot(*(s - c)))
        assert np.dot(s - c, c) > 0 and np.hypot(*(s - c)) < 1.0
        assert np.hypot(*grad_phi_at(sc.make_obstacle_map(), sc.make_source_field(), *s)) < 1e-9


def test_averaged_field_is_the_rotated_scaled_gradient():
    sc = load_scenario("particle_static")
    X, Y, U, V = averaged_field(sc, n=21)
    i, j = 5, 14
    g = np.array(grad_phi_at(sc.make_obstacle_map(), sc.make_source_field(), X[i, j], Y[i, j]))
    e = sc.esc
    assert np.array([U[i, j], V[i, j]]) == pytest.approx(averaged_matrix(e.omega, e.alpha, e.C, e.h) @ g, rel=1e-12)
    # outside the free space the field is not defined
    assert np.isnan(U[0, 0]) and np.isnan(V[0, 0])
