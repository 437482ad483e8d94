"""Ellipse obstacles: O_i = {p : (p - c)^T A (p - c) < 1}, A = R(theta) diag(1/a^2, 1/b^2) R(theta)^T,
beta_i(p) = (p - c)^T A (p - c) - 1."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from .shapes import ray_quadratic_roots, segments_meet_frame

__all__ = ["EllipseObstacle", "boundary_distance"]


@dataclasses.dataclass(frozen=True)
class EllipseObstacle:
    """An ellipse of centre c, semi-axes (a, b) and rotation theta [rad] of the first semi-axis."""

    center: tuple[float, float]
    semi_axes: tuple[float, float]
    angle: float = 0.0  # rotation theta [rad] of the first semi-axis from the x axis
    known: bool = True

    @functools.cached_property
    def matrix(self) -> np.ndarray:
        """A = R(theta) diag(1/a^2, 1/b^2) R(theta)^T."""
        c, s = np.cos(self.angle), np.sin(self.angle)
        R = np.array([[c, -s], [s, c]])
        return R @ np.diag([self.semi_axes[0] ** -2, self.semi_axes[1] ** -2]) @ R.T

    @functools.cached_property
    def _coefficients(self) -> tuple[float, float, float]:
        A = self.matrix
        return float(A[0, 0]), float(A[0, 1]), float(A[1, 1])

    @property
    def bounding_radius(self) -> float:
        return max(self.semi_axes)

    @property
    def inradius(self) -> float:
        return min(self.semi_axes)

    @property
    def curvature_radius(self) -> float:
        """b^2 / a, at the ends of the major axis (a >= b the semi-axes)."""
        return min(self.semi_axes) ** 2 / max(self.semi_axes)

    def beta(self, x, y):
        a, b, c = self._coefficients
        dx = x - self.center[0]
        dy = y - self.center[1]
        return a * dx * dx + 2.0 * b * dx * dy + c * dy * dy - 1.0

    def quadric(self):
        """beta = (p - c)^T A (p - c) - 1 as the quadric (c, (A_xx, A_xy, A_yy), 1)."""
        return self.center, self._coefficients, 1.0

    def grad_beta(self, x, y):
        a, b, c = self._coefficients
        dx = x - self.center[0]
        dy = y - self.center[1]
        return (2.0 * (a * dx + b * dy), 2.0 * (b * dx + c * dy))

    def _point(self, theta):
        a, b = self.semi_axes
        c, s = np.cos(self.angle), np.sin(self.angle)
        u, v = a * np.cos(theta), b * np.sin(theta)
        return self.center[0] + c * u - s * v, self.center[1] + s * u + c * v

    def signed_distance(self, x, y):
        """Distance to the boundary (negative inside), exact to rounding: ``boundary_distance`` in the
        ellipse's own frame."""
        scalar = np.ndim(x) == 0 and np.ndim(y) == 0
        x, y = np.broadcast_arrays(np.atleast_1d(np.asarray(x, dtype=float)), np.atleast_1d(np.asarray(y, dtype=float)))
        a, b = self.semi_axes
        c, s = np.cos(self.angle), np.sin(self.angle)
        u = c * (x - self.center[0]) + s * (y - self.center[1])
        v = -s * (x - self.center[0]) + c * (y - self.center[1])
        d = boundary_distance(a, b, u, v) if a >= b else boundary_distance(b, a, v, u)
        out = np.where((u / a) ** 2 + (v / b) ** 2 < 1.0, -d, d)
        return float(out.ravel()[0]) if scalar else out

    def distance_at(self, x: float, y: float) -> float:
        return float(self.signed_distance(x, y))

    def outline(self, n: int = 200) -> np.ndarray:
        return np.column_stack(self._point(np.linspace(0.0, 2.0 * np.pi, n)))

    def frame(self) -> tuple[np.ndarray, np.ndarray]:
        """(c, R(theta) diag(a, b)): the closed ellipse is {c + L u : |u| <= 1}."""
        c, s = math.cos(self.angle), math.sin(self.angle)
        return (np.asarray(self.center, dtype=float),
                np.array([[c, -s], [s, c]]) @ np.diag([float(self.semi_axes[0]), float(self.semi_axes[1])]))

    def segments_meet(self, starts, ends) -> np.ndarray:
        """Whether each closed segment [starts[i], ends[i]] (N x 2 each) meets the closed ellipse (exact): the
        segment in the ellipse's normalised frame against the unit circle."""
        return segments_meet_frame(*self.frame(), starts, ends)

    def inflated(self, margin: float) -> "EllipseObstacle":
        """The ellipse with both semi-axes grown by ``margin``, which contains the margin-offset curve."""
        if margin == 0.0:
            return self
        return dataclasses.replace(self, semi_axes=(self.semi_axes[0] + margin, self.semi_axes[1] + margin))

    def ray_distances(self, origin, directions) -> np.ndarray:
        o = np.asarray(origin, dtype=float) - np.asarray(self.center, dtype=float)
        d = np.asarray(directions, dtype=float)
        Ad = d @ self.matrix
        return ray_quadratic_roots(np.einsum("ij,ij->i", Ad, d), Ad @ o, np.full(len(d), o @ self.matrix @ o - 1.0))

    def rectangle_clearance(self, x, y, theta, half_length: float, half_width: float) -> np.ndarray:
        """The nearest of 64 points on the rectangle's boundary (an approximation, exact at those points)."""
        x, y, theta = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (x, y, theta))
        n = 16
        t = np.linspace(-1, 1, n, endpoint=False)
        hl, hw = half_length, half_width
        local = np.concatenate([np.column_stack([hl * t, np.full(n, hw)]), np.column_stack([np.full(n, -hl), hw * t]),
                                np.column_stack([-hl * t, np.full(n, -hw)]), np.column_stack([np.full(n, hl), -hw * t])])
        c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
        px = x[:, None] + c * local[:, 0] - s * local[:, 1]
        py = y[:, None] + s * local[:, 0] + c * local[:, 1]
        return np.min(self.signed_distance(px.ravel(), py.ravel()).reshape(px.shape), axis=1)

    def rectangle_clearance_at(self, x: float, y: float, theta: float, half_length: float,
                               half_width: float) -> float:
        return float(self.rectangle_clearance(x, y, theta, half_length, half_width)[0])

    def same_as(self, other, tolerance: float) -> bool:
        if type(other) is not type(self):
            return False
        if math.hypot(self.center[0] - other.center[0], self.center[1] - other.center[1]) > tolerance:
            return False
        return bool(np.max(np.abs(np.subtract(self.semi_axes, other.semi_axes))) <= tolerance
                    and abs(np.sin(self.angle - other.angle)) * max(self.semi_axes) <= tolerance)

    def describe(self) -> dict:
        return {"center": list(self.center), "semi_axes": list(self.semi_axes), "angle_rad": self.angle}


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
