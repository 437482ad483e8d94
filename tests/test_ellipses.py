"""Ellipse obstacles through the same small beta interface: geometry, phi, and the known-ellipse run."""

import numpy as np
from pydrake.autodiffutils import AutoDiffXd, ExtractGradient, InitializeAutoDiff

from navesc_drake import load_scenario, simulate
from navesc_drake.systems import NavigationFunction_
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


def test_ellipse_distance_is_the_nearest_boundary_point():
    """signed_distance against an independent minimisation: the squared distance to the boundary point
    c + R(theta) (a cos s, b sin s), minimised over s from the best of 4,000 samples (scipy, bounded to
    one sample spacing either side), for random ellipses (aspect up to 100) and points inside, near,
    on the axes and far away; the sign is the side."""
    from scipy.optimize import minimize_scalar

    rng = np.random.default_rng(11)
    s = np.linspace(0.0, 2.0 * np.pi, 4000, endpoint=False)
    for _ in range(40):
        a, b = rng.uniform(0.02, 2.0), rng.uniform(0.02, 2.0)
        e = EllipseObstacle(tuple(rng.uniform(-1, 1, 2)), (a, b), rng.uniform(-np.pi, np.pi))
        c, sn = np.cos(e.angle), np.sin(e.angle)
        R = np.array([[c, -sn], [sn, c]])
        local = rng.normal(0.0, max(a, b), (25, 2)) * rng.choice([0.01, 0.5, 1.0, 20.0], (25, 1))
        local[:3] = [[0.0, 0.0], [0.5 * a, 0.0], [0.0, 1.5 * b]]  # the centre and points on the axes
        pts = np.array(e.center) + local @ R.T
        got = e.signed_distance(pts[:, 0], pts[:, 1])

        def boundary(t):  # (2, len(t)) points
            t = np.atleast_1d(t)
            return np.array(e.center)[:, None] + R @ np.array([a * np.cos(t), b * np.sin(t)])

        samples = boundary(s)
        for p, d in zip(pts, got):
            d2 = lambda t: float(np.sum((boundary(t)[:, 0] - p) ** 2))  # noqa: E731
            t0 = s[np.argmin(np.sum((samples - p[:, None]) ** 2, axis=0))]
            best = minimize_scalar(d2, bounds=(t0 - 2e-3, t0 + 2e-3), method="bounded", options={"xatol": 1e-13})
            inside = float(e.beta(*p)) < 0
            assert (d < 0) == inside
            assert abs(abs(d) - np.sqrt(best.fun)) < 1e-8 * max(1.0, abs(d))
    # a circle, and a circle stretched by 1e-9, near the centre: r - |p|, with no cancellation in r0 - 1
    for a in (0.3, 0.3 * (1 + 1e-9)):
        e = EllipseObstacle((0.5, -0.2), (a, 0.3), 0.7)
        tol = 1e-15 if a == 0.3 else 1e-9  # the stretched boundary lies 3e-10 m beyond the circle at most
        for p in ((1e-9, 0.0), (1e-9, 2e-9), (0.0, 1e-12), (0.1, 1e-9)):
            x = 0.5 + p[0] * np.cos(0.7) - p[1] * np.sin(0.7)
            y = -0.2 + p[0] * np.sin(0.7) + p[1] * np.cos(0.7)
            assert abs(e.signed_distance(x, y) + (0.3 - np.hypot(*p))) < tol
    assert np.isnan(EllipseObstacle((0.0, 0.0), (0.5, 0.2)).signed_distance(np.nan, 1.0))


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


def _rectangle_clearance_by_samples(e, x, y, theta, hl, hw, n=4_000):
    """The least signed distance over n points a side of the rectangle's boundary (within a spacing of the
    truth where the rectangle and ellipse are apart: the signed distance is 1-Lipschitz), and whether
    some sample is inside the ellipse or the rectangle holds its centre."""
    t = np.linspace(-1.0, 1.0, n)
    local = np.concatenate([np.column_stack([hl * t, np.full(n, hw)]), np.column_stack([np.full(n, -hl), hw * t]),
                            np.column_stack([-hl * t, np.full(n, -hw)]), np.column_stack([np.full(n, hl), -hw * t])])
    c, s = np.cos(theta), np.sin(theta)
    least = e.signed_distance(x + c * local[:, 0] - s * local[:, 1], y + s * local[:, 0] + c * local[:, 1]).min()
    u = c * (e.center[0] - x) + s * (e.center[1] - y)
    v = -s * (e.center[0] - x) + c * (e.center[1] - y)
    return least, least <= 0 or (abs(u) <= hl and abs(v) <= hw), 2 * max(hl, hw) / (n - 1)


def test_a_rectangle_clears_an_ellipse_exactly():
    """The rectangle's clearance to an ellipse against dense samples of its boundary, for random ellipses
    (aspect up to 40), rectangles and poses: apart, it is the samples' least to within their spacing
    (and never above it); meeting (a sample inside, or the centre held), it is <= 0; and it is 0 where the
    rectangle touches: an ellipse's tip between two corners, which a few boundary samples would miss."""
    rng = np.random.default_rng(7)
    apart = 0
    for _ in range(250):
        a, b = rng.uniform(0.02, 0.8, 2)
        e = EllipseObstacle(tuple(rng.uniform(-0.5, 0.5, 2)), (a, b), rng.uniform(0.0, np.pi))
        hl, hw = rng.uniform(0.05, 0.4), rng.uniform(0.05, 0.3)
        x, y, theta = *rng.uniform(-1.2, 1.2, 2), rng.uniform(-np.pi, np.pi)
        value = e.rectangle_clearance(x, y, theta, hl, hw)[0]
        assert value == e.rectangle_clearance_at(x, y, theta, hl, hw)
        least, meet, spacing = _rectangle_clearance_by_samples(e, x, y, theta, hl, hw)
        if meet:
            assert value <= 0.0
        else:
            apart += 1
            assert least - spacing <= value <= least + 1e-12
    assert apart > 60
    # a thin ellipse's tip 1 mm into the middle of a 0.6 m side: a sample of every 2 cm misses it
    e = EllipseObstacle((0.0, 0.5), (0.3, 0.01), np.pi / 2)  # its tip at y = 0.2
    for gap in (-1e-3, 0.0, 1e-3):
        np.testing.assert_allclose(e.rectangle_clearance(0.0, 0.2 - 0.15 - gap, 0.0, 0.3, 0.15), [gap], atol=1e-12)
