"""Ellipse obstacles: O_i = {p : (p - c)^T A (p - c) < 1}, A = R(theta) diag(1/a^2, 1/b^2) R(theta)^T,
beta_i(p) = (p - c)^T A (p - c) - 1: the planar ``ellipsoid.Ellipsoidal``, with the parts only the plane has
(the outline, the clearance of a robot's rectangle)."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from .ellipsoid import Ellipsoidal

__all__ = ["EllipseObstacle"]


@dataclasses.dataclass(frozen=True)
class EllipseObstacle(Ellipsoidal):
    """An ellipse of centre c, semi-axes (a, b) and rotation theta [rad] of the first semi-axis."""

    center: tuple[float, float]
    semi_axes: tuple[float, float]
    angle: float = 0.0  # rotation theta [rad] of the first semi-axis from the x axis
    known: bool = True

    @functools.cached_property
    def rotation(self) -> np.ndarray:
        """R(theta) = [[cos theta, -sin theta], [sin theta, cos theta]]."""
        c, s = math.cos(self.angle), math.sin(self.angle)
        return np.array([[c, -s], [s, c]])

    def _point(self, theta):
        a, b = self.semi_axes
        c, s = np.cos(self.angle), np.sin(self.angle)
        u, v = a * np.cos(theta), b * np.sin(theta)
        return self.center[0] + c * u - s * v, self.center[1] + s * u + c * v

    def outline(self, n: int = 200) -> np.ndarray:
        return np.column_stack(self._point(np.linspace(0.0, 2.0 * np.pi, n)))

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

    def turned_from(self, other) -> float:
        """|sin(theta - theta')| max(a, b): an ellipse turned by pi is itself."""
        return abs(np.sin(self.angle - other.angle)) * max(self.semi_axes)

    def describe(self) -> dict:
        return {"center": list(self.center), "semi_axes": list(self.semi_axes), "angle_rad": self.angle}
