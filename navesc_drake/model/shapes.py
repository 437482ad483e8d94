"""What every convex shape of a world offers, and the product beta = prod_j beta_j over several of them.

A shape is the negative set of a function beta (positive in free space). The navigation function needs only
``beta`` and ``grad_beta``, written with arithmetic alone so that they accept floats, numpy arrays,
``AutoDiffXd`` and ``symbolic.Expression``; clearance reports, the lidar, map updates and figures use the
rest. A new convex shape is one module implementing ``ConvexShape`` (and one YAML registration in
``config.obstacles``); no system changes.
"""

from __future__ import annotations

from typing import Protocol, Sequence

import numpy as np

__all__ = ["ConvexShape", "product_and_gradient"]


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
        """n boundary points (n x 2), for figures and overlap checks."""

    @property
    def bounding_radius(self) -> float:
        """Radius of a disc about ``center`` that contains the shape."""

    @property
    def inradius(self) -> float:
        """Radius of the largest disc about ``center`` inside the shape."""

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


def product_and_gradient(shapes: Sequence[ConvexShape], x, y):
    """beta = prod_j beta_j and grad beta = sum_j grad beta_j prod_{l != j} beta_l, scalar-generic.

    Prefix and suffix products keep it O(n) and exact on a boundary (no division by beta_j).
    """
    betas = [s.beta(x, y) for s in shapes]
    grads = [s.grad_beta(x, y) for s in shapes]
    n = len(betas)
    prefix = [1.0] * (n + 1)
    for j in range(n):
        prefix[j + 1] = prefix[j] * betas[j]
    suffix = [1.0] * (n + 1)
    for j in range(n - 1, -1, -1):
        suffix[j] = suffix[j + 1] * betas[j]
    gx = 0.0
    gy = 0.0
    for j in range(n):
        others = prefix[j] * suffix[j + 1]
        gx = gx + grads[j][0] * others
        gy = gy + grads[j][1] * others
    return prefix[n], (gx, gy)
