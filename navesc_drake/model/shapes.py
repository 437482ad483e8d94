"""What every convex shape of a world offers, and the product beta = prod_j beta_j over several of them.

A shape is the negative set of a function beta (positive in free space). The navigation function needs only
``beta`` and ``grad_beta``, written with arithmetic alone so that they accept floats, numpy arrays,
``AutoDiffXd`` and ``symbolic.Expression``; clearance reports, the lidar, map updates and figures use the
rest. A new convex shape is one module implementing ``ConvexShape`` (and one YAML registration in
``config.obstacles``); no system changes.

The exact tests of the scenario check are written on each shape's affine frame: a disc and an ellipse are
both the image c + L u of the closed unit disc |u| <= 1, so that whether two shapes meet is the minimum of
one's normalised beta over the other (a convex quadratic over the unit disc, solved to rounding by
``unit_disc_minimum``), and whether a segment meets a shape is the distance from the segment, in the shape's
normalised frame, to the origin. ``QuadricStack`` holds many quadric betas as arrays, for the figures.
"""

from __future__ import annotations

import dataclasses
from typing import Protocol, Sequence

import numpy as np

__all__ = ["OFFSET_BISECTIONS", "OFFSET_BRACKET", "TOUCH", "ConvexShape", "QuadricStack", "containment_margin",
           "distance", "norms", "offset_points", "overlap_margin", "product_and_gradient", "segment_nearest",
           "segments_meet_frame", "sphere_directions", "unit_disc_minimum"]

# our choice: a margin (normalised beta, about 2 gap / size) at or below this is contact: well above the
# rounding of the computation (1e-15) and far below any gap a scenario means
TOUCH = 1e-9


def norms(v: np.ndarray) -> np.ndarray:
    """|v| of each row (N, n): hypot in the plane (as the planar code always was), else the root of the sum."""
    return np.hypot(v[:, 0], v[:, 1]) if v.shape[1] == 2 else np.sqrt(np.sum(v * v, axis=1))


def distance(a, b) -> float:
    """|a - b| of two points (hypot in the plane, as the planar code always was)."""
    d = np.subtract(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    return float(np.hypot(*d)) if len(d) == 2 else float(np.sqrt(d @ d))


class ConvexShape(Protocol):
    """The interface of an obstacle (or of the workspace, whose beta is positive inside)."""

    center: tuple[float, float]
    known: bool

    def beta(self, x, y):
        """beta(p), scalar-generic."""

    def grad_beta(self, x, y):
        """grad beta(p) as a pair, scalar-generic."""

    def quadric(self):
        """beta as a quadric, for a compiled map slot: (center, (a, b, c), d) with
        beta = a dx^2 + 2 b dx dy + c dy^2 - d, (dx, dy) = p - center; None if beta is not one."""

    def signed_distance(self, x, y):
        """Euclidean distance to the boundary, positive in free space (floats and numpy arrays)."""

    def distance_at(self, x: float, y: float) -> float:
        """``signed_distance`` of one point in plain floats (a witness function's per-step call)."""

    def outline(self, n: int = 200) -> np.ndarray:
        """n boundary points (n x 2), for figures."""

    def frame(self) -> tuple[np.ndarray, np.ndarray]:
        """(c, L): the closed shape is {c + L u : |u| <= 1} (L invertible), for the exact tests."""

    def segments_meet(self, starts, ends) -> np.ndarray:
        """Whether each closed segment [starts[i], ends[i]] (N x 2 each) meets the closed shape (exact)."""

    @property
    def bounding_radius(self) -> float:
        """Radius of a disc about ``center`` that contains the shape."""

    @property
    def inradius(self) -> float:
        """Radius of the largest disc about ``center`` inside the shape."""

    @property
    def curvature_radius(self) -> float:
        """The smallest radius of curvature of the boundary: the distance from outside bends at most
        1 / (curvature_radius + distance) (the certified clearance's second-order bound)."""

    def inflated(self, margin: float) -> "ConvexShape":
        """The shape grown by ``margin`` (shrunk for a negative one); contains the margin-offset curve."""

    def ray_distances(self, origin, directions) -> np.ndarray:
        """Distance along each unit direction from ``origin`` to the boundary (inf where the ray misses)."""

    def rectangle_clearance(self, x, y, theta, half_length: float, half_width: float) -> np.ndarray:
        """Signed clearance of a rectangle centred at (x, y), turned by theta, to this shape."""

    def rectangle_clearance_at(self, x: float, y: float, theta: float, half_length: float,
                               half_width: float) -> float:
        """``rectangle_clearance`` of one pose in plain floats."""

    def same_as(self, other, tolerance: float) -> bool:
        """Whether ``other`` is this shape moved and resized by at most ``tolerance``."""

    def describe(self) -> dict:
        """The shape as plain data (for summary.json)."""


def ray_quadratic_roots(a, b, c):
    """Smallest positive root r of a r^2 + 2 b r + c = 0 (inf where there is none)."""
    disc = b * b - a * c
    ok = disc >= 0
    sq = np.sqrt(np.where(ok, disc, 0.0))
    r1 = (-b - sq) / a
    r2 = (-b + sq) / a
    r = np.where(r1 > 1e-12, r1, np.where(r2 > 1e-12, r2, np.inf))
    return np.where(ok, r, np.full(np.shape(b), np.inf))


def sphere_directions(dimension: int, count: int) -> np.ndarray:
    """``count`` unit vectors spread evenly over the circle (n = 2) or, on a Fibonacci lattice, the sphere
    (n = 3); (count, n)."""
    i = np.arange(count) + 0.5
    if dimension == 2:
        a = 2.0 * np.pi * i / count
        return np.column_stack([np.cos(a), np.sin(a)])
    z = 1.0 - 2.0 * i / count
    a = np.pi * (1.0 + 5.0**0.5) * i
    r = np.sqrt(1.0 - z * z)
    return np.column_stack([r * np.cos(a), r * np.sin(a), z])


OFFSET_BISECTIONS = 60  # our choice: halvings of the bracket [0, bounding_radius], to 2^-60 of it
OFFSET_BRACKET = 1.000001  # our choice: the bracket's outer end, just beyond the bounding radius (beta > 0)


def offset_points(shape: ConvexShape, distance: float, count: int) -> np.ndarray:
    """Points at ``distance`` outside an obstacle's boundary, from ``beta`` and ``grad_beta`` alone (so any
    convex shape has them), (count + 2n, n). The rays leave the shape's center along L u / |L u| for
    ``count`` directions u of ``sphere_directions`` and the 2n directions +-e_i, with L of the shape's
    ``frame``: even in the frame's parameter rather than in angle, so a thin shape's tips are sampled as
    densely as its flanks, and each tip of its principal axes once exactly. The boundary point of each ray
    is found by bisection of beta on [0, bounding_radius], and moved ``distance`` along the outward normal
    grad beta / |grad beta| (for a convex shape its distance to the shape is then ``distance``)."""
    c = np.asarray(shape.center, dtype=float)
    n = len(c)
    u = np.vstack([sphere_directions(n, count), np.eye(n), -np.eye(n)]) @ np.asarray(shape.frame()[1], dtype=float).T
    u /= np.linalg.norm(u, axis=1)[:, None]
    lo, hi = np.zeros(len(u)), np.full(len(u), OFFSET_BRACKET * float(shape.bounding_radius))
    for _ in range(OFFSET_BISECTIONS):
        mid = 0.5 * (lo + hi)
        outside = np.asarray(shape.beta(*(c + mid[:, None] * u).T), dtype=float) > 0.0
        lo, hi = np.where(outside, lo, mid), np.where(outside, mid, hi)
    b = c + hi[:, None] * u
    g = np.column_stack([np.broadcast_to(np.asarray(v, dtype=float), (len(u),)) for v in shape.grad_beta(*b.T)])
    return b + distance * g / np.linalg.norm(g, axis=1)[:, None]


def product_and_gradient(shapes: Sequence[ConvexShape], *p):
    """beta = prod_j beta_j and grad beta = sum_j grad beta_j prod_{l != j} beta_l at the point p (its n
    coordinates), scalar-generic.

    Prefix and suffix products keep it O(n) and exact on a boundary (no division by beta_j).
    """
    betas = [s.beta(*p) for s in shapes]
    grads = [s.grad_beta(*p) for s in shapes]
    n = len(betas)
    prefix = [1.0] * (n + 1)
    for j in range(n):
        prefix[j + 1] = prefix[j] * betas[j]
    suffix = [1.0] * (n + 1)
    for j in range(n - 1, -1, -1):
        suffix[j] = suffix[j + 1] * betas[j]
    grad = [0.0] * len(p)
    for j in range(n):
        others = prefix[j] * suffix[j + 1]
        for i in range(len(p)):
            grad[i] = grad[i] + grads[j][i] * others
    return prefix[n], tuple(grad)


@dataclasses.dataclass(frozen=True)
class QuadricStack:
    """The betas of several shapes that are quadrics, as arrays: beta_i = a_i dx^2 + 2 b_i dx dy + c_i dy^2 - d_i
    with (dx, dy) = p - center_i; ``of`` gives None if some shape's beta is not one."""

    center: np.ndarray  # (n, 2)
    coefficients: np.ndarray  # (n, 3): a, b, c
    offset: np.ndarray  # (n,): d

    @staticmethod
    def of(shapes: Sequence[ConvexShape]) -> "QuadricStack | None":
        forms = [s.quadric() if hasattr(s, "quadric") else None for s in shapes]
        if any(f is None for f in forms):
            return None
        return QuadricStack(np.array([f[0] for f in forms], dtype=float).reshape(-1, 2),
                            np.array([f[1] for f in forms], dtype=float).reshape(-1, 3),
                            np.array([f[2] for f in forms], dtype=float))

    def beta_and_gradient(self, x, y, with_gradient: bool = True):
        """beta_i at the points (x, y) (1-D, P each) as a (P, n) array, and its gradient (two (P, n) arrays,
        None without ``with_gradient``)."""
        dx = np.asarray(x, dtype=float)[:, None] - self.center[:, 0]
        dy = np.asarray(y, dtype=float)[:, None] - self.center[:, 1]
        a, b, c = self.coefficients.T
        beta = a * dx * dx + 2.0 * b * dx * dy + c * dy * dy - self.offset
        if not with_gradient:
            return beta, None
        return beta, (2.0 * (a * dx + b * dy), 2.0 * (b * dx + c * dy))


BISECTIONS = 200  # our choice: more than the 2 x 53 halvings that bring a bracket of doubles to one ulp


def unit_disc_minimum(M, g, c, boundary: bool = False) -> np.ndarray:
    """min of u^T M u + 2 g^T u + c over the closed unit disc |u| <= 1 (on the circle |u| = 1 with
    ``boundary``), for a batch: M (N, 2, 2) symmetric, g (N, 2), c (N,); exact to rounding.

    In M's eigenbasis (m1 <= m2, g~ = V^T g): an interior minimum u = -g~ / m where M > 0 and |u| <= 1;
    else the minimum is on the circle, at u = -(M + lambda I)^(-1) g with lambda >= -m1 the root of
    sum_k g~_k^2 / (m_k + lambda)^2 = 1 (decreasing on (-m1, inf), bracketed by [-m1, -m1 + |g|]), found by
    bisection; where g~_1 vanishes (the hard case) u_1 takes what |u| = 1 leaves. The value is taken at the
    unit vector found, where the quadratic is stationary, so an error in u costs only its square."""
    M, g, c = np.asarray(M, dtype=float), np.asarray(g, dtype=float), np.asarray(c, dtype=float)
    m, V = np.linalg.eigh(M)
    gt = np.einsum("nji,nj->ni", V, g)
    lo = -m[:, 0]
    hi = lo + norms(gt)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(BISECTIONS):
            mid = 0.5 * (lo + hi)
            norm2 = np.sum((gt / (m + mid[:, None])) ** 2, axis=1)
            outside = (norm2 > 1.0) | ~np.isfinite(norm2)
            new_lo, new_hi = np.where(outside, mid, lo), np.where(outside, hi, mid)
            if np.array_equal(new_lo, lo) and np.array_equal(new_hi, hi):
                break
            lo, hi = new_lo, new_hi
        lam = hi
        u = -gt / (m + lam[:, None])
        u = np.where(np.isfinite(u), u, 0.0)
        u1 = np.sqrt(np.maximum(1.0 - np.sum(u[:, 1:] ** 2, axis=1), 0.0))
        u[:, 0] = np.where(np.abs(u[:, 0]) < u1, np.where(gt[:, 0] > 0, -u1, u1), u[:, 0])  # the hard case
        u /= np.maximum(norms(u), np.finfo(float).tiny)[:, None]
        on_circle = np.sum(m * u * u, axis=1) + 2.0 * np.sum(gt * u, axis=1) + c
        if boundary:
            return on_circle
        u_in = -gt / m
        inside = (m[:, 0] > 0) & (np.sum(np.where(np.isfinite(u_in), u_in, np.inf) ** 2, axis=1) <= 1.0)
        interior = c + np.sum(np.where(inside[:, None], gt * u_in, 0.0), axis=1)
    return np.where(inside, np.minimum(interior, on_circle), on_circle)


def _frames(shapes) -> tuple[np.ndarray, np.ndarray]:
    pairs = [s.frame() for s in shapes]
    n = len(pairs[0][0])
    return (np.array([p[0] for p in pairs], dtype=float).reshape(-1, n),
            np.array([p[1] for p in pairs], dtype=float).reshape(-1, n, n))


def overlap_margin(first: Sequence[ConvexShape], second: Sequence[ConvexShape]) -> np.ndarray:
    """For each pair (first[i], second[i]): the minimum over the closed shape first[i] of second[i]'s
    normalised beta |L^(-1) (p - c)|^2 - 1 (0 on its boundary). Positive: the two are disjoint; 0: they touch;
    negative: they overlap. Exact to rounding (a convex quadratic over the unit disc)."""
    if not len(first):
        return np.zeros(0)
    ci, Li = _frames(first)
    cj, Lj = _frames(second)
    inv = np.linalg.inv(Lj)
    d = np.einsum("nij,nj->ni", inv, ci - cj)
    B = inv @ Li
    M = np.swapaxes(B, 1, 2) @ B
    g = np.einsum("nji,nj->ni", B, d)
    return unit_disc_minimum(M, g, np.sum(d * d, axis=1) - 1.0)


def containment_margin(shapes: Sequence[ConvexShape], center, radius: float) -> np.ndarray:
    """For each shape: 1 - max over it of |p - center|^2 / radius^2, its margin inside the disc (center,
    radius). Positive: strictly inside; 0: it touches the circle; negative: it leaves the disc. Exact to
    rounding (the maximum of a quadratic over the unit disc)."""
    if not len(shapes):
        return np.zeros(0)
    c, L = _frames(shapes)
    d = (c - np.asarray(center, dtype=float)) / radius
    B = L / radius
    M = np.swapaxes(B, 1, 2) @ B
    g = np.einsum("nji,nj->ni", B, d)
    return 1.0 + unit_disc_minimum(-M, -g, -np.sum(d * d, axis=1))


def segments_meet_frame(center, L, starts, ends) -> np.ndarray:
    """Whether each closed segment [starts[i], ends[i]] meets {center + L u : |u| <= 1}: in the normalised
    frame u = L^(-1) (p - center) the segment's nearest point to the origin is at most 1 away (exact)."""
    inv = np.linalg.inv(np.asarray(L, dtype=float))
    n = len(inv)
    nearest = segment_nearest((np.asarray(starts, dtype=float).reshape(-1, n) - center) @ inv.T,
                              (np.asarray(ends, dtype=float).reshape(-1, n) - center) @ inv.T)
    return np.sum(nearest * nearest, axis=1) <= 1.0


def segment_nearest(a, b) -> np.ndarray:
    """The point of each closed segment [a[i], b[i]] (N x n each) nearest to the origin: a + s (b - a) with
    s = -a . (b - a) / |b - a|^2 clipped to [0, 1] (s = 0 for a segment of one point)."""
    v = b - a
    vv = np.sum(v * v, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.clip(np.where(vv > 0, -np.sum(a * v, axis=1) / vv, 0.0), 0.0, 1.0)
    return a + s[:, None] * v
