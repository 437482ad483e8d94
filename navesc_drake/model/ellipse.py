"""Ellipse obstacles: O_i = {p : (p - c)^T A (p - c) < 1}, A = R(theta) diag(1/a^2, 1/b^2) R(theta)^T,
beta_i(p) = (p - c)^T A (p - c) - 1: the planar ``ellipsoid.Ellipsoidal``, with the parts only the plane has
(the outline, the exact clearance of a robot's rectangle)."""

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
        """Signed clearance of the rectangle centred at (x, y), turned by theta, to the ellipse (exact where
        they are apart): the least over the rectangle's four edges, below 0 wherever the rectangle holds c.

        An edge L(t) = L0 + t (L1 - L0), t in [0, 1], with unit normal n and the line's offset
        d = n . (L0 - c): the line misses the ellipse when |d| > h(n) = sqrt(n^T A^-1 n) (the support
        function), at the distance |d| - h(n), reached at the foot t* of the support point
        T = c + sign(d) A^-1 n / h(n). The signed distance is convex along the edge, so the edge's least is
        |d| - h(n) when t* is in [0, 1], else at the nearer end; an edge that meets the ellipse
        (``segments_meet``, exact) takes min(|d| - h(n), its ends') <= 0, which is 0 where it touches.
        A rectangle that holds the whole ellipse (no edge meets it, c inside) gets minus c's depth in it."""
        x, y, theta = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float)) for v in (x, y, theta)))
        hl, hw = half_length, half_width
        local = np.array([[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw]])
        c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
        corners = np.stack([x[:, None] + c * local[:, 0] - s * local[:, 1],
                            y[:, None] + s * local[:, 0] + c * local[:, 1]], axis=-1)  # (m, 4, 2)
        ends = np.roll(corners, -1, axis=1)  # edge j runs from corner j to corner j + 1
        at_corner = self.signed_distance(corners[..., 0], corners[..., 1])
        nearer_end = np.minimum(at_corner, np.roll(at_corner, -1, axis=1))
        edge = ends - corners
        n = np.stack([edge[..., 1], -edge[..., 0]], axis=-1) / np.linalg.norm(edge, axis=-1, keepdims=True)
        d = np.sum(n * (corners - np.asarray(self.center, dtype=float)), axis=-1)
        R, a = self.rotation, np.asarray(self.semi_axes, dtype=float)
        inverse = R @ np.diag(a * a) @ R.T  # A^-1
        An = n @ inverse
        h = np.sqrt(np.sum(An * n, axis=-1))
        support = np.asarray(self.center, dtype=float) + np.sign(d)[..., None] * An / h[..., None]
        foot = np.sum((support - corners) * edge, axis=-1) / np.sum(edge * edge, axis=-1)
        line_gap = np.abs(d) - h
        meets = self.segments_meet(corners.reshape(-1, 2), ends.reshape(-1, 2)).reshape(d.shape)
        within = (foot >= 0.0) & (foot <= 1.0)
        edges = np.where(meets | ((line_gap > 0) & within), np.minimum(line_gap, nearer_end), nearer_end).min(axis=1)
        dx, dy = self.center[0] - x, self.center[1] - y
        c, s = c[:, 0], s[:, 0]
        depth = np.minimum(hl - np.abs(c * dx + s * dy), hw - np.abs(c * dy - s * dx))  # c's, in the body frame
        return np.where(depth >= 0.0, np.minimum(edges, -depth), edges)

    def rectangle_clearance_at(self, x: float, y: float, theta: float, half_length: float,
                               half_width: float) -> float:
        return float(self.rectangle_clearance(x, y, theta, half_length, half_width)[0])

    def turned_from(self, other) -> float:
        """|sin(theta - theta')| max(a, b): an ellipse turned by pi is itself."""
        return abs(np.sin(self.angle - other.angle)) * max(self.semi_axes)

    def describe(self) -> dict:
        return {"center": list(self.center), "semi_axes": list(self.semi_axes), "angle_rad": self.angle}
