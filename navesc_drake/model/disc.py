"""Ball shapes in R^n (n = 2: discs; n = 3: spheres), the dimension that of the centre: the ball workspace
and ball obstacles.

* workspace, centre c and radius R:  beta_0(p) = R^2 - |p - c|^2   (positive inside)
* obstacle (c_i, r_i):               beta_i(p) = |p - c_i|^2 - r_i^2 (positive outside)

A point is its n coordinates, each a float, a numpy array, AutoDiffXd or Expression: ``beta(*p)``,
``grad_beta(*p)`` (n components), ``signed_distance(*p)``. In the plane the arithmetic is exactly the 2-D
shapes' (|p - c| by hypot); the figures' outlines and the footprint rectangles are 2-D only.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .shapes import ray_quadratic_roots

__all__ = ["DiscObstacle", "DiscWorkspace"]


def _squared_distance(center, p):
    """|p - c|^2, scalar-generic, summed in coordinate order (in the plane: dx dx + dy dy)."""
    out = None
    for pi, ci in zip(p, center):
        d = pi - ci
        out = d * d if out is None else out + d * d
    return out


def _distance(center, p):
    """|p - c| in floats or arrays: hypot in the plane (as the 2-D shapes always were), else the root."""
    d = [np.asarray(pi, dtype=float) - ci for pi, ci in zip(p, center)]
    return np.hypot(*d) if len(d) == 2 else np.sqrt(sum(di * di for di in d))


def _float_distance(a, b) -> float:
    """|a - b| of two points in floats (hypot in the plane)."""
    return math.hypot(a[0] - b[0], a[1] - b[1]) if len(a) == 2 else math.dist(a, b)


def _check_point(center, p) -> None:
    if len(p) != len(center):
        raise ValueError(f"a point of {len(p)} coordinates for a shape in R^{len(center)}")


def _segment_distance(center, radius, starts, ends) -> np.ndarray:
    """Distance from each closed segment [starts[i], ends[i]] (N x n each) to the ball (0 where it meets it)."""
    c = np.asarray(center, dtype=float)
    n = len(c)
    a = np.asarray(starts, dtype=float).reshape(-1, n) - c
    v = np.asarray(ends, dtype=float).reshape(-1, n) - c - a
    vv = np.sum(v * v, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.clip(np.where(vv > 0, -np.sum(a * v, axis=1) / vv, 0.0), 0.0, 1.0)
    nearest = a + s[:, None] * v
    norm = np.hypot(nearest[:, 0], nearest[:, 1]) if n == 2 else np.linalg.norm(nearest, axis=1)
    return np.maximum(norm - radius, 0.0)


def _circle(center, radius, n: int) -> np.ndarray:
    s = np.linspace(0.0, 2.0 * np.pi, n)
    return np.column_stack([center[0] + radius * np.cos(s), center[1] + radius * np.sin(s)])


def _disc_rays(center, radius, origin, directions) -> np.ndarray:
    o = np.asarray(origin, dtype=float) - np.asarray(center, dtype=float)
    d = np.asarray(directions, dtype=float)
    return ray_quadratic_roots(np.ones(len(d)), d @ o, np.full(len(d), o @ o - radius * radius))


@dataclasses.dataclass(frozen=True)
class DiscWorkspace:
    """The workspace X = {p : |p - c| <= R} in R^n; beta_0(p) = R^2 - |p - c|^2."""

    center: tuple
    radius: float

    @property
    def dimension(self) -> int:
        return len(self.center)

    def beta(self, *p):
        return self.radius**2 - _squared_distance(self.center, p)

    def quadric(self):
        """beta_0 = r^2 - |p - c|^2 as the planar quadric (c, (-1, 0, -1), -r^2); None in space."""
        return (self.center, (-1.0, 0.0, -1.0), -self.radius**2) if self.dimension == 2 else None

    def grad_beta(self, *p):
        return tuple(-2.0 * (pi - ci) for pi, ci in zip(p, self.center))

    def signed_distance(self, *p):
        _check_point(self.center, p)
        return self.radius - _distance(self.center, p)

    def outline(self, n: int = 400) -> np.ndarray:
        return _circle(self.center, self.radius, n)

    def ray_distances(self, origin, directions) -> np.ndarray:
        """Distance from ``origin`` (inside) along each unit direction to the wall."""
        return _disc_rays(self.center, self.radius, origin, directions)

    def rectangle_clearance(self, x, y, theta, half_length: float, half_width: float) -> np.ndarray:
        """R minus the farthest corner's distance to the centre: exact for a rectangle inside a disc."""
        c, s = np.cos(theta), np.sin(theta)
        far = np.zeros_like(np.asarray(x, dtype=float))
        for sx, sy in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
            px = x + c * sx * half_length - s * sy * half_width - self.center[0]
            py = y + s * sx * half_length + c * sy * half_width - self.center[1]
            far = np.maximum(far, np.hypot(px, py))
        return self.radius - far

    def rectangle_clearance_at(self, x: float, y: float, theta: float, half_length: float,
                               half_width: float) -> float:
        """``rectangle_clearance`` for one pose in plain floats (a witness function's per-step call)."""
        c, s = math.cos(theta), math.sin(theta)
        far = 0.0
        for sx, sy in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
            far = max(far, math.hypot(x + c * sx * half_length - s * sy * half_width - self.center[0],
                                      y + s * sx * half_length + c * sy * half_width - self.center[1]))
        return self.radius - far

    def distance_at(self, *p: float) -> float:
        """``signed_distance`` for one point in plain floats."""
        return self.radius - _float_distance(p, self.center)


@dataclasses.dataclass(frozen=True)
class DiscObstacle:
    """The open ball O_i = {p : |p - c_i| < r_i} in R^n (a disc, or a sphere); beta_i(p) = |p - c_i|^2 - r_i^2.

    ``known`` says whether the agent knows the obstacle from the start (the paper's set K).
    """

    center: tuple
    radius: float
    known: bool = True

    @property
    def dimension(self) -> int:
        return len(self.center)

    def beta(self, *p):
        return _squared_distance(self.center, p) - self.radius**2

    def quadric(self):
        """beta = |p - c|^2 - r^2 as the planar quadric (c, (1, 0, 1), r^2); None in space."""
        return (self.center, (1.0, 0.0, 1.0), self.radius**2) if self.dimension == 2 else None

    def grad_beta(self, *p):
        return tuple(2.0 * (pi - ci) for pi, ci in zip(p, self.center))

    @property
    def bounding_radius(self) -> float:
        return self.radius

    @property
    def inradius(self) -> float:
        return self.radius

    @property
    def curvature_radius(self) -> float:
        return self.radius

    def signed_distance(self, *p):
        _check_point(self.center, p)
        return _distance(self.center, p) - self.radius

    def distance_at(self, *p: float) -> float:
        """``signed_distance`` for one point in plain floats."""
        return _float_distance(p, self.center) - self.radius

    def outline(self, n: int = 200) -> np.ndarray:
        return _circle(self.center, self.radius, n)

    def frame(self) -> tuple[np.ndarray, np.ndarray]:
        """(c, r I): the closed ball is {c + r u : |u| <= 1}."""
        return np.asarray(self.center, dtype=float), self.radius * np.eye(self.dimension)

    def segment_distance(self, starts, ends) -> np.ndarray:
        """Distance from each closed segment [starts[i], ends[i]] (N x n each) to the ball (exact; 0 where the
        segment meets it): the distance from the centre to the segment's nearest point, less the radius."""
        if self.dimension != 2:
            return _segment_distance(self.center, self.radius, starts, ends)
        c = np.asarray(self.center, dtype=float)
        a = np.asarray(starts, dtype=float).reshape(-1, 2) - c
        v = np.asarray(ends, dtype=float).reshape(-1, 2) - c - a
        vv = np.sum(v * v, axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            s = np.clip(np.where(vv > 0, -np.sum(a * v, axis=1) / vv, 0.0), 0.0, 1.0)
        nearest = a + s[:, None] * v
        return np.maximum(np.hypot(nearest[:, 0], nearest[:, 1]) - self.radius, 0.0)

    def segments_meet(self, starts, ends) -> np.ndarray:
        """Whether each closed segment meets the closed disc: ``segment_distance`` is 0."""
        return self.segment_distance(starts, ends) <= 0.0

    def inflated(self, margin: float) -> "DiscObstacle":
        """The disc of radius r + margin (exact)."""
        return self if margin == 0.0 else dataclasses.replace(self, radius=self.radius + margin)

    def ray_distances(self, origin, directions) -> np.ndarray:
        return _disc_rays(self.center, self.radius, origin, directions)

    def rectangle_clearance(self, x, y, theta, half_length: float, half_width: float) -> np.ndarray:
        """Distance from the disc's centre to the rectangle, minus the radius (exact)."""
        c, s = np.cos(theta), np.sin(theta)
        dx, dy = self.center[0] - x, self.center[1] - y
        u, v = c * dx + s * dy, -s * dx + c * dy  # the disc centre in the body frame
        qx, qy = np.abs(u) - half_length, np.abs(v) - half_width
        outside = np.hypot(np.maximum(qx, 0), np.maximum(qy, 0))
        inside = np.minimum(np.maximum(qx, qy), 0)
        return outside + inside - self.radius

    def rectangle_clearance_at(self, x: float, y: float, theta: float, half_length: float,
                               half_width: float) -> float:
        """``rectangle_clearance`` for one pose in plain floats."""
        c, s = math.cos(theta), math.sin(theta)
        dx, dy = self.center[0] - x, self.center[1] - y
        qx, qy = abs(c * dx + s * dy) - half_length, abs(-s * dx + c * dy) - half_width
        return math.hypot(max(qx, 0.0), max(qy, 0.0)) + min(max(qx, qy), 0.0) - self.radius

    def same_as(self, other, tolerance: float) -> bool:
        if type(other) is not type(self) or other.dimension != self.dimension:
            return False
        moved = _float_distance(self.center, other.center)
        return moved <= tolerance and abs(self.radius - other.radius) <= tolerance

    def describe(self) -> dict:
        return {"center": list(self.center), "radius": self.radius}
