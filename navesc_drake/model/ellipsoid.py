"""Ellipsoid obstacles in space: O_i = {p : (p - c)^T A (p - c) < 1}, A = R diag(1/a^2, 1/b^2, 1/c^2) R^T,
beta_i(p) = (p - c)^T A (p - c) - 1, with R the rotation of roll, pitch and yaw (R = Rz(yaw) Ry(pitch)
Rx(roll), Drake's RollPitchYaw) that takes the body axes to the world's."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from .ellipse import boundary_distance
from .shapes import ray_quadratic_roots, segments_meet_frame

__all__ = ["EllipsoidObstacle", "ellipsoid_distance", "rotation_rpy"]

AXIS_SNAP = 1e-10  # our choice: a body coordinate below 1e-10 of its semi-axis is taken as 0
BISECTIONS = 200  # our choice: more than the 2 x 53 halvings that bring a bracket of doubles to one ulp


def rotation_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll) [rad]."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw),
                              math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


@dataclasses.dataclass(frozen=True)
class EllipsoidObstacle:
    """An ellipsoid of centre c, semi-axes (a, b, c) along its body axes, turned by ``rpy`` [rad]."""

    center: tuple
    semi_axes: tuple
    rpy: tuple = (0.0, 0.0, 0.0)
    known: bool = True

    dimension = 3

    @functools.cached_property
    def rotation(self) -> np.ndarray:
        return rotation_rpy(*self.rpy)

    @functools.cached_property
    def matrix(self) -> np.ndarray:
        """A = R diag(1/a^2, 1/b^2, 1/c^2) R^T."""
        R = self.rotation
        return R @ np.diag(np.asarray(self.semi_axes, dtype=float) ** -2) @ R.T

    @functools.cached_property
    def _entries(self) -> tuple:
        A = self.matrix
        return tuple(tuple(float(v) for v in row) for row in A)

    @property
    def bounding_radius(self) -> float:
        return max(self.semi_axes)

    @property
    def inradius(self) -> float:
        return min(self.semi_axes)

    @property
    def curvature_radius(self) -> float:
        """c^2 / a, the smaller principal radius at the ends of the major axis (a >= b >= c)."""
        return min(self.semi_axes) ** 2 / max(self.semi_axes)

    def beta(self, *p):
        A = self._entries
        d = [pi - ci for pi, ci in zip(p, self.center)]
        out = -1.0
        for i in range(3):
            row = A[i][i] * d[i]
            for j in range(3):
                if j != i:
                    row = row + A[i][j] * d[j]
            out = out + d[i] * row
        return out

    def grad_beta(self, *p):
        A = self._entries
        d = [pi - ci for pi, ci in zip(p, self.center)]
        return tuple(2.0 * (A[i][0] * d[0] + A[i][1] * d[1] + A[i][2] * d[2]) for i in range(3))

    def quadric(self):
        """None: the compiled map slots' quadric form is planar (the compiled path evaluates ``beta``)."""
        return None

    def _body(self, *p) -> np.ndarray:
        """The points in the body frame, (N, 3)."""
        q = np.column_stack([np.ravel(np.asarray(pi, dtype=float)) for pi in np.broadcast_arrays(*p)])
        return (q - np.asarray(self.center, dtype=float)) @ self.rotation

    def signed_distance(self, *p):
        """Distance to the surface (negative inside), exact to rounding (``ellipsoid_distance``)."""
        if len(p) != 3:
            raise ValueError(f"a point of {len(p)} coordinates for a shape in R^3")
        shape = np.broadcast(*[np.asarray(pi) for pi in p]).shape
        y = self._body(*p)
        a = np.asarray(self.semi_axes, dtype=float)
        d = ellipsoid_distance(a, y)
        out = np.where(np.sum((y / a) ** 2, axis=1) < 1.0, -d, d)
        return float(out[0]) if shape == () else out.reshape(shape)

    def distance_at(self, *p: float) -> float:
        return float(self.signed_distance(*p))

    def frame(self) -> tuple[np.ndarray, np.ndarray]:
        """(c, R diag(a, b, c)): the closed ellipsoid is {c + L u : |u| <= 1}."""
        return np.asarray(self.center, dtype=float), self.rotation @ np.diag(np.asarray(self.semi_axes, dtype=float))

    def segments_meet(self, starts, ends) -> np.ndarray:
        """Whether each closed segment meets the closed ellipsoid (exact, in its normalised frame)."""
        return segments_meet_frame(*self.frame(), starts, ends)

    def inflated(self, margin: float) -> "EllipsoidObstacle":
        """Every semi-axis grown by ``margin``: an ellipsoid that contains the margin-offset surface."""
        if margin == 0.0:
            return self
        return dataclasses.replace(self, semi_axes=tuple(float(a) + margin for a in self.semi_axes))

    def ray_distances(self, origin, directions) -> np.ndarray:
        o = np.asarray(origin, dtype=float) - np.asarray(self.center, dtype=float)
        d = np.asarray(directions, dtype=float).reshape(-1, 3)
        Ad = d @ self.matrix
        return ray_quadratic_roots(np.einsum("ij,ij->i", Ad, d), Ad @ o, np.full(len(d), o @ self.matrix @ o - 1.0))

    def same_as(self, other, tolerance: float) -> bool:
        if type(other) is not type(self):
            return False
        if math.dist(self.center, other.center) > tolerance:
            return False
        turned = np.abs(self.rotation - other.rotation).max() * max(self.semi_axes)
        return bool(np.max(np.abs(np.subtract(self.semi_axes, other.semi_axes))) <= tolerance and turned <= tolerance)

    def describe(self) -> dict:
        return {"center": list(self.center), "semi_axes": list(self.semi_axes), "rpy_rad": list(self.rpy)}


def ellipsoid_distance(semi_axes, y) -> np.ndarray:
    """Distance from the points y (N, 3, in the body frame) to the surface sum_i (x_i / e_i)^2 = 1, inside or
    outside (after Eberly, "Distance from a point to an ellipse, an ellipsoid, or a hyperellipsoid", 2013).

    With the axes sorted e0 >= e1 >= e2 and y_i >= 0 by symmetry: where every y_i > 0 the nearest point is
    x_i = r_i y_i / (s + r_i), r_i = (e_i / e2)^2, at the root s of
    F(s) = sum_i (r_i z_i / (s + r_i))^2 - 1 (z_i = y_i / e_i), bracketed by [z2 - 1, |r z| - 1] (or
    [z2 - 1, 0] inside) and found by bisection. A point with some y_i = 0 is the planar problem in the other
    two axes (``ellipse.boundary_distance``), except a point inside on the plane y2 = 0 whose nearest point
    leaves it (x2 > 0, the closed form); on the e2 axis the nearest point is the pole. A coordinate within
    AXIS_SNAP of a body plane is taken on it."""
    e = np.asarray(semi_axes, dtype=float)
    order = np.argsort(-e, kind="stable")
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
