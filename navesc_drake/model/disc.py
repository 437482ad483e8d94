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

from .scalar import FLOATS, total
from .shapes import norms, ray_quadratic_roots, segment_nearest

__all__ = ["DiscObstacle", "DiscWorkspace"]


def _squared_distance(center, p):
    """|p - c|^2, scalar-generic, summed in coordinate order (in the plane: dx dx + dy dy)."""
    d = [pi - ci for pi, ci in zip(p, center)]
    return total(di * di for di in d)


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


@dataclasses.dataclass(frozen=True)
class _Ball:
    """What the ball workspace and a ball obstacle share: their beta is SIGN (|p - c|^2 - r^2), SIGN = -1 for
    the workspace (positive inside), +1 for an obstacle (positive outside)."""

    center: tuple
    radius: float

    SIGN = 1.0

    @property
    def dimension(self) -> int:
        return len(self.center)

    def quadric(self):
        """beta = SIGN (|p - c|^2 - r^2) as the planar quadric (c, (SIGN, 0, SIGN), SIGN r^2); None in space."""
        return (self.center, (self.SIGN, 0.0, self.SIGN), self.SIGN * self.radius**2) if self.dimension == 2 else None

    def grad_beta(self, *p):
        """grad beta = 2 SIGN (p - c)."""
        k = 2.0 * self.SIGN
        return tuple(k * (pi - ci) for pi, ci in zip(p, self.center))

    def ray_distances(self, origin, directions) -> np.ndarray:
        """Distance along each unit direction from ``origin`` to the sphere |p - c| = r (for the workspace,
        from inside to the wall)."""
        o = np.asarray(origin, dtype=float) - np.asarray(self.center, dtype=float)
        d = np.asarray(directions, dtype=float)
        return ray_quadratic_roots(np.ones(len(d)), d @ o, np.full(len(d), o @ o - self.radius * self.radius))

    def outline(self, n: int = 200) -> np.ndarray:
        s = np.linspace(0.0, 2.0 * np.pi, n)
        return np.column_stack([self.center[0] + self.radius * np.cos(s), self.center[1] + self.radius * np.sin(s)])

    def rectangle_clearance(self, x, y, theta, half_length: float, half_width: float) -> np.ndarray:
        """Signed clearance of the rectangle centred at (x, y), turned by theta (``_rectangle`` in numpy)."""
        return self._rectangle(np, x, y, theta, half_length, half_width)

    def rectangle_clearance_at(self, x: float, y: float, theta: float, half_length: float,
                               half_width: float) -> float:
        """``rectangle_clearance`` for one pose in plain floats (a witness function's per-step call)."""
        return self._rectangle(FLOATS, x, y, theta, half_length, half_width)


@dataclasses.dataclass(frozen=True)
class DiscWorkspace(_Ball):
    """The workspace X = {p : |p - c| <= R} in R^n; beta_0(p) = R^2 - |p - c|^2."""

    SIGN = -1.0

    def beta(self, *p):
        return self.radius**2 - _squared_distance(self.center, p)

    def signed_distance(self, *p):
        _check_point(self.center, p)
        return self.radius - _distance(self.center, p)

    def outline(self, n: int = 400) -> np.ndarray:
        return super().outline(n)

    def _rectangle(self, m, x, y, theta, half_length: float, half_width: float):
        """R minus the farthest corner's distance to the centre: exact for a rectangle inside a disc (m: the
        maths, numpy or plain floats)."""
        c, s = m.cos(theta), m.sin(theta)
        far = 0.0
        for sx, sy in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
            far = m.maximum(far, m.hypot(x + c * sx * half_length - s * sy * half_width - self.center[0],
                                         y + s * sx * half_length + c * sy * half_width - self.center[1]))
        return self.radius - far

    def distance_at(self, *p: float) -> float:
        """``signed_distance`` for one point in plain floats."""
        return self.radius - _float_distance(p, self.center)


@dataclasses.dataclass(frozen=True)
class DiscObstacle(_Ball):
    """The open ball O_i = {p : |p - c_i| < r_i} in R^n (a disc, or a sphere); beta_i(p) = |p - c_i|^2 - r_i^2.

    ``known`` says whether the agent knows the obstacle from the start (the paper's set K).
    """

    known: bool = True

    def beta(self, *p):
        return _squared_distance(self.center, p) - self.radius**2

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

    def frame(self) -> tuple[np.ndarray, np.ndarray]:
        """(c, r I): the closed ball is {c + r u : |u| <= 1}."""
        return np.asarray(self.center, dtype=float), self.radius * np.eye(self.dimension)

    def segment_distance(self, starts, ends) -> np.ndarray:
        """Distance from each closed segment [starts[i], ends[i]] (N x n each) to the ball (exact; 0 where the
        segment meets it): the distance from the centre to the segment's nearest point, less the radius."""
        c = np.asarray(self.center, dtype=float)
        nearest = segment_nearest(np.asarray(starts, dtype=float).reshape(-1, self.dimension) - c,
                                  np.asarray(ends, dtype=float).reshape(-1, self.dimension) - c)
        return np.maximum(norms(nearest) - self.radius, 0.0)

    def segments_meet(self, starts, ends) -> np.ndarray:
        """Whether each closed segment meets the closed disc: ``segment_distance`` is 0."""
        return self.segment_distance(starts, ends) <= 0.0

    def inflated(self, margin: float) -> "DiscObstacle":
        """The disc of radius r + margin (exact)."""
        return self if margin == 0.0 else dataclasses.replace(self, radius=self.radius + margin)

    def _rectangle(self, m, x, y, theta, half_length: float, half_width: float):
        """Distance from the disc's centre to the rectangle, minus the radius (exact; m: the maths, numpy or
        plain floats)."""
        c, s = m.cos(theta), m.sin(theta)
        dx, dy = self.center[0] - x, self.center[1] - y
        u, v = c * dx + s * dy, -s * dx + c * dy  # the disc centre in the body frame
        qx, qy = abs(u) - half_length, abs(v) - half_width
        return m.hypot(m.maximum(qx, 0.0), m.maximum(qy, 0.0)) + m.minimum(m.maximum(qx, qy), 0.0) - self.radius

    def same_as(self, other, tolerance: float) -> bool:
        if type(other) is not type(self) or other.dimension != self.dimension:
            return False
        moved = _float_distance(self.center, other.center)
        return moved <= tolerance and abs(self.radius - other.radius) <= tolerance

    def describe(self) -> dict:
        return {"center": list(self.center), "radius": self.radius}
