"""Ellipsoid obstacles in R^n (n = 2: ellipses; n = 3: ellipsoids), the dimension that of the centre:
O_i = {p : (p - c)^T A (p - c) < 1}, A = R diag(1/e_1^2, ..., 1/e_n^2) R^T, beta_i(p) = (p - c)^T A (p - c) - 1,
with e the semi-axes along the body axes and R the rotation that takes the body axes to the world's: in the
plane R(theta) of the first semi-axis's angle (``ellipse.EllipseObstacle``), in space the rotation of roll,
pitch and yaw (R = Rz(yaw) Ry(pitch) Rx(roll), Drake's RollPitchYaw; ``EllipsoidObstacle``).

``Ellipsoidal`` holds the maths of every dimension (beta, its gradient, the signed distance, the affine
frame, rays, segments); each variant adds its rotation, its ``describe`` and how far two of it are turned."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from .scalar import total
from .shapes import BISECTIONS, ray_quadratic_roots, segments_meet_frame

__all__ = ["Ellipsoidal", "EllipsoidObstacle", "boundary_distance", "ellipsoid_distance", "rotation_rpy"]

AXIS_SNAP = 1e-10  # our choice: a body coordinate below 1e-10 of its semi-axis is taken as 0


def rotation_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll) [rad]."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw),
                              math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


class Ellipsoidal:
    """What an ellipsoid of centre c, semi-axes e along its body axes and rotation ``rotation`` offers, in
    any dimension (a mixin of the variants, which are the frozen dataclasses holding the fields)."""

    center: tuple
    semi_axes: tuple
    known: bool

    @property
    def dimension(self) -> int:
        return len(self.center)

    @functools.cached_property
    def matrix(self) -> np.ndarray:
        """A = R diag(1/e_1^2, ..., 1/e_n^2) R^T."""
        R = self.rotation
        return R @ np.diag([float(e) ** -2 for e in self.semi_axes]) @ R.T

    @functools.cached_property
    def _terms(self) -> tuple:
        """beta + 1 as the sum over i <= j of k_ij d_i d_j (d = p - c): k_ii = A_ii, k_ij = 2 A_ij (i < j)."""
        A, n = self.matrix, self.dimension
        return tuple((float(A[i, j]) * (1.0 if i == j else 2.0), i, j) for i in range(n) for j in range(i, n))

    @functools.cached_property
    def _rows(self) -> tuple:
        """A's rows, each entry read from the upper triangle (so that A is symmetric exactly)."""
        A, n = self.matrix, self.dimension
        return tuple(tuple(float(A[min(i, j), max(i, j)]) for j in range(n)) for i in range(n))

    @property
    def bounding_radius(self) -> float:
        return max(self.semi_axes)

    @property
    def inradius(self) -> float:
        return min(self.semi_axes)

    @property
    def curvature_radius(self) -> float:
        """e_min^2 / e_max, the smallest principal radius, at the ends of the major axis."""
        return min(self.semi_axes) ** 2 / max(self.semi_axes)

    def beta(self, *p):
        d = [pi - ci for pi, ci in zip(p, self.center)]
        return total(k * d[i] * d[j] for k, i, j in self._terms) - 1.0

    def grad_beta(self, *p):
        d = [pi - ci for pi, ci in zip(p, self.center)]
        return tuple(2.0 * total(a * di for a, di in zip(row, d)) for row in self._rows)

    def quadric(self):
        """beta = (p - c)^T A (p - c) - 1 as the planar quadric (c, (A_xx, A_xy, A_yy), 1); None in space (the
        compiled map slots' quadric form is planar: the compiled path evaluates ``beta``)."""
        if self.dimension != 2:
            return None
        return self.center, (self._rows[0][0], self._rows[0][1], self._rows[1][1]), 1.0

    def signed_distance(self, *p):
        """Distance to the boundary (negative inside), exact to rounding (``ellipsoid_distance`` in the body
        frame, y = R^T (p - c))."""
        if len(p) != self.dimension:
            raise ValueError(f"a point of {len(p)} coordinates for a shape in R^{self.dimension}")
        shape = np.broadcast(*[np.asarray(pi) for pi in p]).shape
        q = np.column_stack([np.ravel(np.asarray(pi, dtype=float)) for pi in np.broadcast_arrays(*p)])
        y = self._body(q - np.asarray(self.center, dtype=float))
        a = np.asarray(self.semi_axes, dtype=float)
        d = ellipsoid_distance(a, y)
        out = np.where(np.sum((y / a) ** 2, axis=1) < 1.0, -d, d)
        return float(out[0]) if shape == () else out.reshape(shape)

    def distance_at(self, *p: float) -> float:
        return float(self.signed_distance(*p))

    def _body(self, d) -> np.ndarray:
        """R^T d of the rows d (N, n): y_j = sum_k d_k R_kj, summed in k's order (in the plane, as the ellipse
        always was: u = cos theta dx + sin theta dy, v = -sin theta dx + cos theta dy)."""
        R = self.rotation
        y = d[:, :1] * R[0]
        for k in range(1, self.dimension):
            y = y + d[:, k:k + 1] * R[k]
        return y

    def frame(self) -> tuple[np.ndarray, np.ndarray]:
        """(c, R diag(e)): the closed ellipsoid is {c + L u : |u| <= 1}."""
        return np.asarray(self.center, dtype=float), self.rotation @ np.diag(np.asarray(self.semi_axes, dtype=float))

    def segments_meet(self, starts, ends) -> np.ndarray:
        """Whether each closed segment [starts[i], ends[i]] (N x n each) meets the closed ellipsoid (exact): the
        segment in its normalised frame against the unit ball."""
        return segments_meet_frame(*self.frame(), starts, ends)

    def inflated(self, margin: float):
        """Every semi-axis grown by ``margin``: an ellipsoid that contains the margin-offset boundary."""
        if margin == 0.0:
            return self
        return dataclasses.replace(self, semi_axes=tuple(float(a) + margin for a in self.semi_axes))

    def ray_distances(self, origin, directions) -> np.ndarray:
        o = np.asarray(origin, dtype=float) - np.asarray(self.center, dtype=float)
        d = np.asarray(directions, dtype=float).reshape(-1, self.dimension)
        Ad = d @ self.matrix
        return ray_quadratic_roots(np.einsum("ij,ij->i", Ad, d), Ad @ o, np.full(len(d), o @ self.matrix @ o - 1.0))

    def same_as(self, other, tolerance: float) -> bool:
        """Same type, centres and semi-axes within ``tolerance``, and turned (``turned_from``) by at most it."""
        if type(other) is not type(self):
            return False
        if math.dist(self.center, other.center) > tolerance:
            return False
        return bool(np.max(np.abs(np.subtract(self.semi_axes, other.semi_axes))) <= tolerance
                    and self.turned_from(other) <= tolerance)


@dataclasses.dataclass(frozen=True)
class EllipsoidObstacle(Ellipsoidal):
    """An ellipsoid of centre c, semi-axes (a, b, c) along its body axes, turned by ``rpy`` [rad]."""

    center: tuple
    semi_axes: tuple
    rpy: tuple = (0.0, 0.0, 0.0)
    known: bool = True

    @functools.cached_property
    def rotation(self) -> np.ndarray:
        return rotation_rpy(*self.rpy)

    def turned_from(self, other) -> float:
        """How far a point of the surface moves between the two rotations, at most: |R - R'|_max max(e)."""
        return np.abs(self.rotation - other.rotation).max() * max(self.semi_axes)

    def describe(self) -> dict:
        return {"center": list(self.center), "semi_axes": list(self.semi_axes), "rpy_rad": list(self.rpy)}


def ellipsoid_distance(semi_axes, y) -> np.ndarray:
    """Distance from the points y (N, n, in the body frame) to the boundary sum_i (x_i / e_i)^2 = 1, inside or
    outside (after Eberly, "Distance from a point to an ellipse, an ellipsoid, or a hyperellipsoid", 2013).

    In the plane: ``boundary_distance`` with the axes sorted. In space, with the axes sorted e0 >= e1 >= e2
    and y_i >= 0 by symmetry: where every y_i > 0 the nearest point is x_i = r_i y_i / (s + r_i),
    r_i = (e_i / e2)^2, at the root s of F(s) = sum_i (r_i z_i / (s + r_i))^2 - 1 (z_i = y_i / e_i),
    bracketed by [z2 - 1, |r z| - 1] (or [z2 - 1, 0] inside) and found by bisection. A point with some
    y_i = 0 is the planar problem in the other two axes (``boundary_distance``), except a point inside on
    the plane y2 = 0 whose nearest point leaves it (x2 > 0, the closed form); on the e2 axis the nearest
    point is the pole. A coordinate within AXIS_SNAP of a body plane is taken on it."""
    e = np.asarray(semi_axes, dtype=float)
    order = np.argsort(-e, kind="stable")
    if len(e) == 2:
        y = np.asarray(y, dtype=float).reshape(-1, 2)[:, order]
        return boundary_distance(*e[order], y[:, 0], y[:, 1])
    e0, e1, e2 = e[order]
    y = np.abs(np.asarray(y, dtype=float).reshape(-1, 3))[:, order]
    # a coordinate within rounding of a body plane is on it: the general root is then 0 / 0 (the distance
    # is 1-Lipschitz, so the snap moves it by at most AXIS_SNAP e_i, below 1e-10 m for a metre)
    y = np.where(y <= AXIS_SNAP * np.array([e0, e1, e2]), 0.0, y)
    y0, y1, y2 = y.T
    z = y / np.array([e0, e1, e2])
    g = np.sum(z * z, axis=1) - 1.0
    r = np.array([(e0 / e2) ** 2, (e1 / e2) ** 2, 1.0])
    lo = z[:, 2] - 1.0
    hi = np.where(g < 0, 0.0, np.linalg.norm(r * z, axis=1) - 1.0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # a spheroid's d0 or d1 is 0
        for _ in range(BISECTIONS):
            mid = 0.5 * (lo + hi)
            f = np.sum((r * z / (mid[:, None] + r)) ** 2, axis=1) - 1.0
            new_lo, new_hi = np.where(f > 0, mid, lo), np.where(f > 0, hi, mid)
            if np.array_equal(new_lo, lo) and np.array_equal(new_hi, hi):
                break
            lo, hi = new_lo, new_hi
        s = 0.5 * (lo + hi)
        x = r * y / (s[:, None] + r)
        general = np.where(g == 0, 0.0, np.linalg.norm(x - y, axis=1))
        # y2 = 0 inside: the nearest point off the plane, where (e0 y0 / d0)^2 + (e1 y1 / d1)^2 < 1
        d0, d1 = (e0 - e2) * (e0 + e2), (e1 - e2) * (e1 + e2)
        u0, u1 = e0 * y0 / max(d0, np.finfo(float).tiny), e1 * y1 / max(d1, np.finfo(float).tiny)
        discr = 1.0 - u0 * u0 - u1 * u1
        off_plane = np.sqrt((e0 * u0 - y0) ** 2 + (e1 * u1 - y1) ** 2 + e2 * e2 * np.maximum(discr, 0.0))
    plane01 = boundary_distance(e0, e1, y0, y1)
    plane02 = boundary_distance(e0, e2, y0, y2)
    plane12 = boundary_distance(e1, e2, y1, y2)
    d = np.where(y2 > 0,
                 np.where(y1 > 0, np.where(y0 > 0, general, plane12), np.where(y0 > 0, plane02, np.abs(y2 - e2))),
                 np.where((u0 < 1) & (u1 < 1) & (discr > 0), off_plane, plane01))
    return np.where(np.isnan(y).any(axis=1), np.nan, d)


def boundary_distance(e0: float, e1: float, u, v, iterations: int = 400) -> np.ndarray:
    """Distance from the points (u, v) to the boundary of the ellipse u^2/e0^2 + v^2/e1^2 = 1, e0 >= e1 > 0,
    inside or outside (after Eberly, "Distance from a point to an ellipse, an ellipsoid, or a
    hyperellipsoid", 2013). By symmetry (y0, y1) = (|u|, |v|). The nearest boundary point is
    x_i = y_i e_i^2 / (t + e_i^2) at the root t > -e1^2 of F(t) = sum_i (e_i y_i / (t + e_i^2))^2 - 1. In
    w = t / e1^2 + 1, z_i = y_i / e_i and r0 = (e0 / e1)^2,

        F(w) = (r0 z0 / (w + r0 - 1))^2 + (z1 / w)^2 - 1,

    convex and decreasing on w > 0, and positive left of both bounds w = z1 and w = r0 (z0 - 1) + 1 (where
    one term alone is 1): Newton's method from the larger bound climbs to the root without passing it,
    vectorised over the points, until no point's w moves (at most ``iterations`` steps). Measuring from
    t = -e1^2 keeps a point near the major axis inside the ellipse exact: there w ~ z1 is tiny. On the
    axes the closed forms apply."""
    y0, y1 = np.abs(np.asarray(u, dtype=float)), np.abs(np.asarray(v, dtype=float))
    z0, z1 = y0 / e0, y1 / e1
    r0 = (e0 / e1) ** 2
    rm1 = (e0 - e1) * (e0 + e1) / (e1 * e1)  # r0 - 1 without cancellation (a near-circle)
    n0 = r0 * z0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        w = np.maximum(z1, n0 - rm1)
        for _ in range(iterations):
            p0, p1 = n0 / (w + rm1), z1 / w
            f = p0 * p0 + p1 * p1 - 1.0
            slope = -2.0 * (p0 * p0 / (w + rm1) + p1 * p1 / w)
            step = np.where((f > 0) & (slope < 0), w - f / slope, w)
            if np.array_equal(step, w, equal_nan=True):
                break
            w = step
        x0, x1 = r0 * y0 / (w + rm1), y1 / w
        general = np.hypot(x0 - y0, x1 - y1)
        # v = 0 (on the major axis): the nearest point is off the axis while e0 y0 < e0^2 - e1^2
        ratio = e0 * y0 / max((e0 - e1) * (e0 + e1), np.finfo(float).tiny)
        off_axis = np.hypot(e0 * ratio - y0, e1 * np.sqrt(np.maximum(1.0 - ratio * ratio, 0.0)))
        on_major = np.where(ratio < 1.0, off_axis, np.abs(y0 - e0))
    on_boundary = z0 * z0 + z1 * z1 == 1.0
    d = np.where(y1 > 0, np.where(y0 > 0, np.where(on_boundary, 0.0, general), np.abs(y1 - e1)), on_major)
    return np.where(np.isnan(y0) | np.isnan(y1), np.nan, d)
