"""Ellipse obstacles through the same small beta interface: geometry, phi, and the known-ellipse run."""

import numpy as np
from pydrake.autodiffutils import AutoDiffXd, ExtractGradient, InitializeAutoDiff

from navesc_drake import NavigationFunction_, load_scenario, simulate
from navesc_drake.model.navigation import grad_phi_at, phi_at
from navesc_drake.model.ellipse import EllipseObstacle


def test_ellipse_beta_gradient_and_distance():
    e = EllipseObstacle((1.0, -0.5), (0.5, 0.2), 0.4)
    pts = e.outline(64)
    assert np.abs(e.beta(*pts.T)).max() < 1e-12
    g = np.array(e.grad_beta(*pts.T)).T
    n = g / np.linalg.norm(g, axis=1)[:, None]
    for d in (0.3, 0.05, -0.02):  # along the normal, the signed distance is d (inside: negative)
        q = pts + d * n
        np.testing.assert_allclose(e.signed_distance(q[:, 0], q[:, 1]), d, atol=1e-9)
    x, y, h = 1.7, 0.3, 1e-6
    fd = ((e.beta(x + h, y) - e.beta(x - h, y)) / (2 * h), (e.beta(x, y + h) - e.beta(x, y - h)) / (2 * h))
    np.testing.assert_allclose(e.grad_beta(x, y), fd, rtol=1e-7)


def test_phi_on_an_ellipse_world():
    sc = load_scenario("particle_ellipses")
    m, f, w = sc.make_obstacle_map(), sc.make_source_field(), sc.make_world()
    for o in w.obstacles:
        pts = o.outline(50)
        np.testing.assert_allclose(phi_at(m, f, *pts.T), 1.0, atol=1e-12)
    # closed-form gradient against autodiff through the NavigationFunction system
    nav = NavigationFunction_[AutoDiffXd](m)
    ctx = nav.CreateDefaultContext()
    p = np.array([0.4, 1.9])
    q = InitializeAutoDiff(p).flatten()
    f0 = q[0] * q[0] + q[1] * q[1]
    nav.GetInputPort("q").FixValue(ctx, q)
    nav.GetInputPort("f0").FixValue(ctx, [f0])
    phi = nav.GetOutputPort("phi").Eval(ctx)
    np.testing.assert_allclose(ExtractGradient(phi).flatten(), grad_phi_at(m, f, *p), rtol=1e-9)


def test_known_ellipse_world_reaches_the_source():
    r = simulate(load_scenario("particle_ellipses"))
    assert r.summary["reached"] and not r.summary["collided"] and r.summary["min_clearance_m"] > 0
