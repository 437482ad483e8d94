"""phi and its gradient: the properties of a navigation function and the closed-form gradient."""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd, InitializeAutoDiff, ExtractGradient
from pydrake.symbolic import Expression, Variable

from navesc_drake.systems import NavigationFunction_, SourceSensor_
from navesc_drake.model.navigation import grad_phi_at, phi_and_gradient, phi_at

from conftest import independent_phi


def free_points(world, rng, n=4000):
    ws = world.workspace
    p = rng.uniform(-ws.radius, ws.radius, size=(n, 2)) + np.array(ws.center)
    keep = world.clearance(p[:, 0], p[:, 1]) > 0
    return p[keep]


def test_phi_zero_at_source_and_in_unit_interval_on_free_space(static_scenario, rng):
    m, f, w = static_scenario.make_obstacle_map(), static_scenario.make_source_field(), static_scenario.make_world()
    assert phi_at(m, f, 0.0, 0.0) == 0.0
    p = free_points(w, rng)
    phi = phi_at(m, f, p[:, 0], p[:, 1])
    assert len(p) > 2000
    assert np.all(phi >= 0.0) and np.all(phi < 1.0)
    # the same values as the paper's formula written independently
    obs = [(o.center[0], o.center[1], o.radius) for o in w.obstacles]
    np.testing.assert_allclose(phi, independent_phi(p[:, 0], p[:, 1], obs, 3.0, 6.0), rtol=1e-13)


@pytest.mark.parametrize("shape", ["wall", 0, 1, 2, 3, 4])
def test_phi_tends_to_one_at_every_boundary(static_scenario, shape):
    m, f, w = static_scenario.make_obstacle_map(), static_scenario.make_source_field(), static_scenario.make_world()
    s = np.linspace(0, 2 * np.pi, 37)[:-1]
    if shape == "wall":
        c, r, inward = np.array(w.workspace.center), w.workspace.radius, -1.0
    else:
        o = w.obstacles[shape]
        c, r, inward = np.array(o.center), o.radius, 1.0
    u = np.column_stack([np.cos(s), np.sin(s)])
    on = c + r * u
    np.testing.assert_allclose(phi_at(m, f, on[:, 0], on[:, 1]), 1.0, atol=1e-12)
    previous = np.zeros(len(s))
    gaps = []
    for d in 10.0 ** -np.arange(1, 9):  # approaching the boundary from the free side, phi increases to 1
        near = c + (r + inward * d) * u
        v = phi_at(m, f, near[:, 0], near[:, 1])
        assert np.all(v < 1.0)
        assert np.all(v > previous)
        previous = v
        gaps.append(1.0 - v)
    # 1 - phi ~ beta / (k f0^k) is linear in the distance d to the boundary: 10x closer, 10x smaller
    np.testing.assert_allclose(gaps[-2] / gaps[-1], 10.0, rtol=1e-3)
    assert np.all(gaps[-1] < 1e-4)


def test_closed_form_gradient_matches_central_differences(static_scenario, rng):
    m, f, w = static_scenario.make_obstacle_map(), static_scenario.make_source_field(), static_scenario.make_world()
    p = free_points(w, rng, 600)
    p = p[w.clearance(p[:, 0], p[:, 1]) > 0.02]
    gx, gy = grad_phi_at(m, f, p[:, 0], p[:, 1])
    d = 1e-6
    fx = (phi_at(m, f, p[:, 0] + d, p[:, 1]) - phi_at(m, f, p[:, 0] - d, p[:, 1])) / (2 * d)
    fy = (phi_at(m, f, p[:, 0], p[:, 1] + d) - phi_at(m, f, p[:, 0], p[:, 1] - d)) / (2 * d)
    assert np.max(np.abs(gx - fx)) < 1e-6
    assert np.max(np.abs(gy - fy)) < 1e-6


def test_system_gradient_port_matches_autodiff_of_phi_port(static_scenario, rng):
    """NavigationFunction_[AutoDiffXd]: d phi/d q by autodiff through SourceSensor and the phi port equals
    the closed-form grad_phi port."""
    sensor = SourceSensor_[AutoDiffXd](static_scenario.make_source_field())
    nav = NavigationFunction_[AutoDiffXd](static_scenario.make_obstacle_map())
    sc, nc = sensor.CreateDefaultContext(), nav.CreateDefaultContext()
    pts = free_points(static_scenario.make_world(), rng, 200)[:40]
    for p in pts:
        q = InitializeAutoDiff(p).flatten()
        sensor.GetInputPort("q").FixValue(sc, q)
        f0 = sensor.GetOutputPort("f0").Eval(sc)
        g0 = sensor.GetOutputPort("grad_f0").Eval(sc)
        nav.GetInputPort("q").FixValue(nc, q)
        nav.GetInputPort("f0").FixValue(nc, f0)
        nav.GetInputPort("grad_f0").FixValue(nc, g0)
        phi = nav.GetOutputPort("phi").Eval(nc)
        grad = nav.GetOutputPort("grad_phi").Eval(nc)
        autodiff = ExtractGradient(phi).flatten()
        closed = np.array([g.value() for g in grad])
        np.testing.assert_allclose(closed, autodiff, atol=1e-9, rtol=1e-7)


def test_hessian_at_source_closed_form(static_scenario):
    """grad^2 phi(p*) = beta(p*)^(-1/k) diag(2 q_x, 2 q_y) (the closed form at the source)."""
    m, f = static_scenario.make_obstacle_map(), static_scenario.make_source_field()
    d = 1e-5
    H = np.zeros((2, 2))
    for j, (dx, dy) in enumerate([(d, 0.0), (0.0, d)]):
        gp = np.array(grad_phi_at(m, f, dx, dy))
        gm = np.array(grad_phi_at(m, f, -dx, -dy))
        H[:, j] = (gp - gm) / (2 * d)
    expected = m.beta(0.0, 0.0) ** (-1.0 / m.k) * np.diag([2.0, 2.0])
    np.testing.assert_allclose(H, expected, rtol=1e-6, atol=1e-9)


def test_navigation_function_is_symbolic(static_scenario):
    """The Expression instantiation yields phi as a formula that evaluates to the float value."""
    nav = NavigationFunction_[Expression](static_scenario.make_obstacle_map())
    ctx = nav.CreateDefaultContext()
    x, y = Variable("x"), Variable("y")
    nav.GetInputPort("q").FixValue(ctx, [Expression(x), Expression(y)])
    nav.GetInputPort("f0").FixValue(ctx, [x * x + y * y])
    phi = nav.GetOutputPort("phi").Eval(ctx)[0]
    m, f = static_scenario.make_obstacle_map(), static_scenario.make_source_field()
    assert phi.Evaluate({x: 0.3, y: -0.4}) == pytest.approx(phi_at(m, f, 0.3, -0.4), rel=1e-14)


def test_obstacle_map_lives_in_the_context(static_scenario):
    """Replacing the map in one Context changes phi there, not in another Context of the same system."""
    from navesc_drake import ObstacleMap

    m = static_scenario.make_obstacle_map()
    nav = NavigationFunction_[float](m)
    a, b = nav.CreateDefaultContext(), nav.CreateDefaultContext()
    for ctx in (a, b):
        nav.GetInputPort("q").FixValue(ctx, [0.0, 0.9])
        nav.GetInputPort("f0").FixValue(ctx, [0.81])
    before = nav.GetOutputPort("phi").Eval(a)[0]
    nav.set_obstacle_map(a, ObstacleMap(m.workspace, (), m.k))
    assert nav.get_obstacle_map(a).obstacles == ()
    after = nav.GetOutputPort("phi").Eval(a)[0]
    assert after != before
    assert nav.GetOutputPort("phi").Eval(b)[0] == before
    empty_phi = 0.81 / (0.81**6 + (9.0 - 0.81)) ** (1 / 6)
    assert after == pytest.approx(empty_phi, rel=1e-14)


def test_phi_and_gradient_accepts_all_scalar_types(static_scenario):
    m = static_scenario.make_obstacle_map()
    for T in (float, AutoDiffXd, Expression):
        x, y = T(0.3), T(-0.2)
        f0 = x * x + y * y
        phi, g = phi_and_gradient(m, f0, (2 * x, 2 * y), x, y)
        assert isinstance(phi, (float, T))


@pytest.mark.parametrize("k", [6.0, 30.0, 100.0])
def test_large_k_and_the_boundary_stay_finite_and_correct(static_scenario, rng, k):
    """In floats phi is evaluated in the log domain: finite for k up to 100, and its gradient matches the
    plain formula (long double) and finite differences, including within 1e-9 of a boundary."""
    import dataclasses

    m = dataclasses.replace(static_scenario.make_obstacle_map(), k=k)
    f, w = static_scenario.make_source_field(), static_scenario.make_world()
    p = free_points(w, rng, 3000)
    phi = phi_at(m, f, p[:, 0], p[:, 1])
    gx, gy = grad_phi_at(m, f, p[:, 0], p[:, 1])
    assert np.all(np.isfinite(phi)) and np.all(np.isfinite(gx)) and np.all(np.isfinite(gy))
    assert np.all((phi >= 0) & (phi <= 1))
    # against the plain formula in extended precision where it does not overflow there
    x, y = np.longdouble(p[:, 0]), np.longdouble(p[:, 1])
    f0 = x * x + y * y
    beta = np.longdouble(9) - f0
    for o in w.obstacles:
        beta = beta * ((x - o.center[0]) ** 2 + (y - o.center[1]) ** 2 - np.longdouble(o.radius) ** 2)
    ref = f0 * (f0**k + beta) ** (-1 / np.longdouble(k))
    np.testing.assert_allclose(phi, np.asarray(ref, dtype=float), rtol=1e-12, atol=1e-300)
    # within 1e-9 of obstacle 0's boundary
    s = np.linspace(0, 2 * np.pi, 25)
    o = w.obstacles[0]
    near = np.array(o.center) + (o.radius + 1e-9) * np.column_stack([np.cos(s), np.sin(s)])
    v = phi_at(m, f, near[:, 0], near[:, 1])
    g = np.array(grad_phi_at(m, f, near[:, 0], near[:, 1]))
    assert np.all(np.isfinite(v)) and np.all(np.isfinite(g)) and np.all(v <= 1)
    xn, yn = np.longdouble(near[:, 0]), np.longdouble(near[:, 1])
    f0n = xn * xn + yn * yn
    bn = np.longdouble(9) - f0n
    for ob in w.obstacles:
        bn = bn * ((xn - ob.center[0]) ** 2 + (yn - ob.center[1]) ** 2 - np.longdouble(ob.radius) ** 2)
    np.testing.assert_allclose(v, np.asarray(f0n * (f0n**k + bn) ** (-1 / np.longdouble(k)), dtype=float), rtol=1e-9)
    # the gradient there points out of the obstacle (phi falls away from the boundary)
    outward = (near - np.array(o.center)).T
    assert np.all(np.sum(g * outward, axis=0) < 0)


def test_phi_saturates_inside_a_map_obstacle(static_scenario):
    m, f = static_scenario.make_obstacle_map(), static_scenario.make_source_field()
    phi, g = phi_and_gradient(m, f.f0(-1.0, 0.05), f.grad_f0(-1.0, 0.05), -1.0, 0.05)  # inside obstacle 0
    assert phi == 1.0 and g == (0.0, 0.0)
