"""Ellipse obstacles: O_i = {p : (p - c)^T A (p - c) < 1}, A = R(theta) diag(1/a^2, 1/b^2) R(theta)^T,
beta_i(p) = (p - c)^T A (p - c) - 1."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from .shapes import ray_quadratic_roots

__all__ = ["EllipseObstacle"]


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

    def _nearest_parameter(self, x, y) -> np.ndarray:
        """The boundary parameter nearest to each point, of 720 samples (bounded memory)."""
        th = np.linspace(0.0, 2.0 * np.pi, 720, endpoint=False)
        bx, by = self._point(th)
        best = np.empty(len(x))
        for i0 in range(0, len(x), 2048):
            sl = slice(i0, i0 + 2048)
            d2 = (x[sl, None] - bx[None, :]) ** 2 + (y[sl, None] - by[None, :]) ** 2
            best[sl] = th[np.argmin(d2, axis=1)]
        return best

    def signed_distance(self, x, y):
        """Distance to the boundary (negative inside): the nearest of 720 boundary samples, refined by
        Newton steps on the boundary parameter."""
        scalar = np.ndim(x) == 0 and np.ndim(y) == 0
        x, y = np.broadcast_arrays(np.atleast_1d(np.asarray(x, dtype=float)), np.atleast_1d(np.asarray(y, dtype=float)))
        shape = x.shape
        x, y = x.ravel(), y.ravel()
        a, b = self.semi_axes
        c, s = np.cos(self.angle), np.sin(self.angle)
        u = c * (x - self.center[0]) + s * (y - self.center[1])
        v = -s * (x - self.center[0]) + c * (y - self.center[1])
        t = self._nearest_parameter(x, y)
        for _ in range(4):  # minimise |(u, v) - (a cos t, b sin t)|^2 over t
            ct, st = np.cos(t), np.sin(t)
            g = (a * ct - u) * (-a * st) + (b * st - v) * (b * ct)
            H = (a * st) ** 2 + (b * ct) ** 2 + (a * ct - u) * (-a * ct) + (b * st - v) * (-b * st)
            t = t - np.where(H > 1e-12, g / np.where(H > 1e-12, H, 1.0), 0.0)
        d = np.hypot(u - a * np.cos(t), v - b * np.sin(t))
        inside = (u / a) ** 2 + (v / b) ** 2 < 1.0
        out = np.where(inside, -d, d).reshape(shape)
        return float(out[0]) if scalar else out

    def distance_at(self, x: float, y: float) -> float:
        return float(self.signed_distance(x, y))

    def outline(self, n: int = 200) -> np.ndarray:
        return np.column_stack(self._point(np.linspace(0.0, 2.0 * np.pi, n)))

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
