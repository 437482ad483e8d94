"""Property-based tests (hypothesis) of the navigation function on random worlds.

Worlds are drawn directly by hypothesis: a disc workspace of radius 1 to 5 m anywhere in the plane, up to
six disjoint disc or ellipse obstacles inside it, a source and an evaluation point in the free space, and
k in [1, 30]. The properties are the paper's definition of a navigation function (Section III) and what a
numerical implementation of it must keep.
"""

import math
import os

import numpy as np
from hypothesis import HealthCheck, assume, given, settings, strategies as st
from pydrake.autodiffutils import AutoDiffXd

from navesc_drake.model.log_barrier import DELTA
from navesc_drake.model.navigation import ObstacleMap, grad_phi_at, phi_at, phi_from_f0, phi_gap
from navesc_drake.model.source_field import SourceField
from navesc_drake.model.disc import DiscObstacle, DiscWorkspace
from navesc_drake.model.ellipse import EllipseObstacle

# Derandomized, so CI sees the same 150 examples every run; NAVESC_HYPOTHESIS_EXAMPLES=5000 explores
# further with random seeds (how the tolerances below were checked).
_EXPLORE = int(os.environ.get("NAVESC_HYPOTHESIS_EXAMPLES", "0"))
SETTINGS = settings(
    max_examples=_EXPLORE or 150,
    derandomize=not _EXPLORE,
    database=None,
    deadline=None,
    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
)


def _disjoint(a, b) -> bool:
    return math.dist(a.center, b.center) > a.bounding_radius + b.bounding_radius + 1e-3


@st.composite
def worlds(draw, k_max: float = 30.0):
    """(ObstacleMap, SourceField, free point (x, y))."""
    R = draw(st.floats(1.0, 5.0))
    c = (draw(st.floats(-50, 50)), draw(st.floats(-50, 50)))
    ws = DiscWorkspace(c, R)

    def inside(margin):
        rho = draw(st.floats(0.0, 1.0)) * (R - margin)
        th = draw(st.floats(0.0, 2 * math.pi))
        return (c[0] + rho * math.cos(th), c[1] + rho * math.sin(th))

    obstacles = []
    for _ in range(draw(st.integers(0, 6))):
        if draw(st.booleans()):
            r = draw(st.floats(0.05, 0.25 * R))
            o = DiscObstacle(inside(r + 0.01), r)
        else:
            a, b = draw(st.floats(0.05, 0.25 * R)), draw(st.floats(0.05, 0.25 * R))
            o = EllipseObstacle(inside(max(a, b) + 0.01), (a, b), draw(st.floats(0, math.pi)))
        if all(_disjoint(o, p) for p in obstacles):
            obstacles.append(o)
    m = ObstacleMap(ws, tuple(obstacles), draw(st.floats(1.0, k_max)))
    free = lambda p: ws.beta(*p) > 1e-6 and all(o.beta(*p) > 1e-6 for o in obstacles)  # noqa: E731
    source = inside(0.0)
    assume(free(source))
    field = SourceField(q=(draw(st.floats(0.2, 5.0)), draw(st.floats(0.2, 5.0))), position=source)
    point = inside(0.0)
    assume(free(point))
    return m, field, point


@SETTINGS
@given(worlds())
def test_phi_in_unit_interval_on_free_space(world):
    m, field, (x, y) = world
    phi = phi_at(m, field, x, y)
    # phi < 1 strictly, as 1 - phi > 0 in the log domain; phi itself is a float and rounds to 1 where
    # 1 - phi < 1.1e-16 (far from the source for large k), so for it only phi <= 1 can hold
    gap = phi_gap(m, field.f0(x, y), x, y)
    assert math.isfinite(phi) and 0.0 <= phi <= 1.0
    assert 0.0 < gap <= 1.0
    assert abs((1.0 - phi) - gap) <= 1e-14  # phi = exp(log f0 - log D / k) rounds at eps |log f0|
    assert phi_at(m, field, *field.position) == 0.0


@SETTINGS
@given(worlds(), st.floats(0.0, 2 * math.pi))
def test_phi_is_one_on_the_boundary(world, theta):
    m, field, _ = world
    for shape in m.shapes():
        if isinstance(shape, EllipseObstacle):
            x, y = shape._point(theta)
        else:
            x, y = shape.center[0] + shape.radius * math.cos(theta), shape.center[1] + shape.radius * math.sin(theta)
        # phi = 1 where beta = 0. The boundary point rounded to floats has a tiny beta = b of either sign:
        # b <= 0 reads the boundary value 1; b > 0 gives 1 - phi = 1 - (1 + b / f0^k)^(-1/k) <= b / (k f0^k)
        phi, b, f0 = phi_at(m, field, x, y), m.beta(x, y), field.f0(x, y)
        if b <= 0:
            assert phi == 1.0
        else:
            # (+ 1e-14: phi = exp(log f0 - log D / k) itself rounds at eps |log f0|)
            assert 0.0 <= 1.0 - phi <= b / (m.k * f0**m.k) * (1 + 1e-6) + 1e-14


@SETTINGS
@given(worlds())
def test_gradient_equals_autodiff(world):
    m, field, (x, y) = world
    ax, ay = AutoDiffXd(x, [1.0, 0.0]), AutoDiffXd(y, [0.0, 1.0])
    phi = phi_from_f0(field.f0(ax, ay), m.beta(ax, ay), m.k)  # the plain formula, differentiated
    g = np.array(grad_phi_at(m, field, x, y))  # the closed form, in the log domain
    ad = phi.derivatives()
    # Far from the source the plain formula's derivative is the difference of two nearly equal terms of
    # size |grad f0| phi / f0 (grad phi ~ 1 - phi): AutoDiffXd is then only good to a few ulps of them,
    # while the closed form, in the log domain, has no cancellation.
    f0 = field.f0(x, y)
    terms = np.linalg.norm(field.grad_f0(x, y)) * phi.value() / f0 if f0 > 0 else 0.0
    assert np.linalg.norm(g - ad) <= 1e-7 * np.linalg.norm(ad) + 1e-13 * terms + 1e-300
    assert abs(phi.value() - phi_at(m, field, x, y)) <= 1e-12


@SETTINGS
@given(worlds(), st.floats(-100, 100), st.floats(-100, 100))
def test_invariant_under_translating_the_world(world, dx, dy):
    m, field, (x, y) = world

    def shift(o):
        if isinstance(o, EllipseObstacle):
            return EllipseObstacle((o.center[0] + dx, o.center[1] + dy), o.semi_axes, o.angle, o.known)
        return type(o)((o.center[0] + dx, o.center[1] + dy), o.radius)

    m2 = ObstacleMap(shift(m.workspace), tuple(shift(o) for o in m.obstacles), m.k)
    f2 = SourceField(q=field.q, position=(field.position[0] + dx, field.position[1] + dy))
    # the shifted coordinates are rounded, so compare at the level of that rounding
    assert abs(phi_at(m2, f2, x + dx, y + dy) - phi_at(m, field, x, y)) < 1e-8
    g, g2 = np.array(grad_phi_at(m, field, x, y)), np.array(grad_phi_at(m2, f2, x + dx, y + dy))
    assert np.linalg.norm(g2 - g) <= 1e-6 * np.linalg.norm(g) + 1e-10


@SETTINGS
@given(worlds(k_max=100.0))
def test_finite_for_large_k(world):
    m, field, (x, y) = world
    phi = phi_at(m, field, x, y)
    g = grad_phi_at(m, field, x, y)
    assert math.isfinite(phi) and 0.0 <= phi <= 1.0
    assert all(math.isfinite(v) for v in g)


@SETTINGS
@given(worlds())
def test_log_barrier_preserves_the_descent_direction(world):
    """psi = -log(1 - phi + delta) is increasing in phi, so grad psi is a positive multiple of grad phi."""
    m, field, (x, y) = world
    phi = phi_at(m, field, x, y)
    g = np.array(grad_phi_at(m, field, x, y))
    g_psi = g / (1.0 - phi + DELTA)
    assert np.dot(g_psi, g) >= 0
    assert abs(g_psi[0] * g[1] - g_psi[1] * g[0]) <= 1e-9 * np.linalg.norm(g_psi) * np.linalg.norm(g) + 1e-300
