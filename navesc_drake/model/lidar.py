"""A simulated 2-D range scanner and the estimation of obstacles from its hits.

``scan`` ray-casts ``beams`` rays over 360 degrees from the robot against the true obstacles and the wall
(each shape's own closed-form ray intersection), with optional Gaussian range noise. Hits on
obstacles (not on the wall) are returned as points; ``HitClusters`` groups them by proximity (a new hit
joins a cluster if it lies within ``join_distance`` of one of its points), and each cluster is fitted:

* circle: the algebraic (Kasa) fit, least squares on x^2 + y^2 + D x + E y + F = 0;
* ellipse: the direct least-squares ellipse fit (Fitzgibbon, Pilu & Fisher 1999, in the numerically
  stable form of Halir & Flusser 1998), converted to centre, semi-axes and rotation;
* auto: the ellipse fit, replaced by the circle fit when its semi-axes differ by less than 5 %.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.spatial import cKDTree

from .disc import DiscObstacle
from .ellipse import EllipseObstacle

__all__ = ["HitClusters", "estimate", "fit_circle", "fit_ellipse", "scan"]


def scan(world, origin, beams: int, max_range: float, noise_std: float = 0.0, rng=None):
    """One 360-degree scan: (hit points (N x 2), index of the obstacle each hit, ranges of all beams)."""
    ang = np.linspace(0.0, 2.0 * np.pi, beams, endpoint=False)
    d = np.column_stack([np.cos(ang), np.sin(ang)])
    best = world.workspace.ray_distances(origin, d)
    which = np.full(beams, -1)
    for i, o in enumerate(world.obstacles):
        r = o.ray_distances(origin, d)
        closer = r < best
        best = np.where(closer, r, best)
        which = np.where(closer, i, which)
    ranges = best.copy()
    if noise_std > 0:
        ranges = ranges + (rng if rng is not None else np.random.default_rng()).normal(0.0, noise_std, beams)
    keep = (which >= 0) & (best <= max_range)
    pts = np.asarray(origin, dtype=float) + ranges[keep, None] * d[keep]
    return pts, which[keep], ranges


def fit_circle(points) -> tuple[tuple[float, float], float]:
    """Algebraic (Kasa) circle fit: centre and radius."""
    x, y = points[:, 0], points[:, 1]
    A = np.column_stack([x, y, np.ones(len(x))])
    (D, E, F), *_ = np.linalg.lstsq(A, -(x * x + y * y), rcond=None)
    cx, cy = -D / 2.0, -E / 2.0
    return (float(cx), float(cy)), float(math.sqrt(max(cx * cx + cy * cy - F, 0.0)))


def fit_ellipse(points):
    """Direct least-squares ellipse fit: (centre, (a, b), angle) or None if the conic is not an ellipse."""
    x, y = points[:, 0], points[:, 1]
    mx, my = x.mean(), y.mean()
    sx = max(np.ptp(x), np.ptp(y), 1e-12)
    u, v = (x - mx) / sx, (y - my) / sx  # normalise for conditioning
    D1 = np.column_stack([u * u, u * v, v * v])
    D2 = np.column_stack([u, v, np.ones(len(u))])
    S1, S2, S3 = D1.T @ D1, D1.T @ D2, D2.T @ D2
    try:
        T = -np.linalg.solve(S3, S2.T)
    except np.linalg.LinAlgError:
        return None
    M = S1 + S2 @ T
    M = np.array([M[2] / 2.0, -M[1], M[0] / 2.0])
    w, vecs = np.linalg.eig(M)
    vecs = np.real(vecs)
    cond = 4 * vecs[0] * vecs[2] - vecs[1] ** 2
    idx = np.nonzero(cond > 0)[0]
    if len(idx) == 0:
        return None
    a1 = vecs[:, idx[0]]
    a2 = T @ a1
    A, B, C, Dc, Ec, Fc = *a1, *a2
    # back to the original coordinates: u = (x - mx)/sx
    den = B * B - 4 * A * C
    if den >= 0:
        return None
    uc = (2 * C * Dc - B * Ec) / den
    vc = (2 * A * Ec - B * Dc) / den
    F0 = A * uc * uc + B * uc * vc + C * vc * vc + Dc * uc + Ec * vc + Fc
    Q = np.array([[A, B / 2.0], [B / 2.0, C]]) / (-F0)
    evals, evecs = np.linalg.eigh(Q)
    if np.any(evals <= 0):
        return None
    axes = sx / np.sqrt(evals)
    angle = math.atan2(evecs[1, 0], evecs[0, 0])
    center = (float(mx + sx * uc), float(my + sx * vc))
    return center, (float(axes[0]), float(axes[1])), float(angle)


def estimate(points, fit: str = "auto"):
    """The obstacle (DiscObstacle or EllipseObstacle, known=True) fitted to a cluster of hits."""
    if fit in ("ellipse", "auto") and len(points) >= 6:
        e = fit_ellipse(points)
        if e is not None:
            center, axes, angle = e
            if fit == "ellipse" or max(axes) / min(axes) > 1.05:
                return EllipseObstacle(center, axes, angle)
    center, radius = fit_circle(points)
    return DiscObstacle(center, radius)


@functools.lru_cache(maxsize=512)
def _band(shape, margin: float) -> tuple:
    """The shape grown and shrunk by ``margin`` (None if it has no inside left): built once per fit, which
    every later scan reads (cached for the 512 latest fits, keyed by the shape's value: the frozen shapes
    that ``estimate`` returns)."""
    return shape.inflated(margin), None if shape.inradius <= margin else shape.inflated(-margin)


def _near_boundary_all(shape, points: np.ndarray, margin: float) -> np.ndarray:
    """Whether each point lies in the band between the shape shrunk and grown by ``margin`` (cheap, no
    distance)."""
    x, y = points[:, 0], points[:, 1]
    grown, shrunk = _band(shape, float(margin))
    outside = (np.asarray(shape.beta(x, y)) > 0) & (np.asarray(grown.beta(x, y)) > 0)
    if shrunk is None:
        return ~outside
    return ~outside & (np.asarray(shrunk.beta(x, y)) >= 0)


def _from_largest_gap(points: np.ndarray) -> np.ndarray:
    """A scan's hits (in beam order, around the circle) starting after the largest jump between
    consecutive hits, the last to the first included: an obstacle seen across the beam at angle 0 is then
    one contiguous run of hits, not two runs that would start two clusters."""
    if len(points) < 3:
        return points
    jumps = np.hypot(*(np.roll(points, -1, axis=0) - points).T)
    return np.roll(points, -(int(np.argmax(jumps)) + 1), axis=0)


class HitClusters:
    """Lidar hits grouped by proximity; immutable (``add`` returns a new object). A hit within
    ``resolution`` of a point already in its cluster adds nothing (the same surface seen again), which
    bounds a cluster by its perimeter / resolution."""

    def __init__(self, clusters: tuple = (), join_distance: float = 0.15, resolution: float = 0.01):
        self.clusters = clusters  # tuple of (N_i x 2) arrays
        self.join_distance = join_distance
        self.resolution = resolution
        self._tree = None  # a k-d tree of every cluster's points, once needed

    def _all_seen(self, pts: np.ndarray) -> bool:
        """Whether every hit lies within ``resolution`` (and ``join_distance``) of a point some cluster
        holds. Exactly then ``add`` changes nothing, whatever the fits: a hit's nearest cluster by the
        rule (at most ``resolution`` * 1.0001 on a fitted boundary, more than ``resolution`` when that is
        positive) is then one of the clusters nearest to it, so it joins a cluster with a point within
        ``resolution`` and adds nothing; a hit farther than ``resolution`` from every point adds itself
        somewhere. Non-finite hits are left to the rule."""
        if not self.resolution > 0 or not np.isfinite(pts).all():
            return False  # (at resolution 0 a hit on a fitted boundary may join a farther cluster)
        if self._tree is None:
            held = np.vstack(self.clusters)
            self._tree = cKDTree(held) if np.isfinite(held).all() else False
        if self._tree is False:  # a cluster holds a non-finite hit: the rule decides hit by hit
            return False
        nearest, _ = self._tree.query(pts, k=1)
        # the tree's distance may differ from np.hypot's (which the loop in ``add`` uses) in the last bits:
        # a hit that close to a threshold is decided on np.hypot's distances to every held point
        unsure = np.flatnonzero(np.minimum(np.abs(nearest - self.resolution), np.abs(nearest - self.join_distance))
                                <= 1e-9 * self.join_distance)
        if len(unsure):
            held = self._tree.data
            nearest[unsure] = np.hypot(pts[unsure, None, 0] - held[None, :, 0],
                                       pts[unsure, None, 1] - held[None, :, 1]).min(axis=1)
        return bool(np.all((nearest <= self.resolution) & (nearest < self.join_distance)))

    def add(self, points, fits=()) -> tuple["HitClusters", set[int]]:
        """The clusters with ``points`` added, and the indices of the clusters that changed. ``fits``
        gives, per cluster, its fitted shape (or None): a hit within ``join_distance`` of that shape's
        boundary joins the cluster too, so the far side of an obstacle seen later is not a new one.

        The hits join one at a time, in order (a hit may join a cluster that an earlier hit of the same
        scan started). A hit joins the cluster nearest to it (its distance to the cluster's points, or
        at most ``resolution`` on the cluster's fitted boundary) if that is within ``join_distance``,
        and adds a point only if none of that cluster lies within ``resolution``; else it starts a
        cluster. The distances of every hit to every cluster are one matrix, kept current as points are
        added; a scan whose every hit is already seen changes nothing and needs no loop (``_all_seen``)."""
        pts = _from_largest_gap(np.asarray(points, dtype=float))
        clusters = list(self.clusters)
        n, m = len(pts), len(clusters)
        if m and n and self._all_seen(pts):
            same = HitClusters(self.clusters, self.join_distance, self.resolution)
            same._tree = self._tree
            return same, set()
        near = np.zeros((n, m), dtype=bool)
        for i, shape in enumerate(fits[:m]):
            if shape is not None:
                near[:, i] = _near_boundary_all(shape, pts, self.join_distance)
        raw = np.full((n, m), np.inf)
        for i, c in enumerate(clusters):
            raw[:, i] = np.hypot(pts[:, None, 0] - c[None, :, 0], pts[:, None, 1] - c[None, :, 1]).min(axis=1)
        joined = self.resolution * 1.0001  # on the fitted obstacle: joins
        added: dict[int, list] = {}  # cluster -> the hits it gains, in order
        near_rows = near.tolist()
        for j, p in enumerate(pts):
            r = raw[j].tolist()  # the decision in plain floats: a handful of clusters
            d = [min(v, joined) if on else v for v, on in zip(r, near_rows[j])]
            best = min(range(len(d)), key=d.__getitem__) if d and min(d) < self.join_distance else None
            if best is not None and r[best] <= self.resolution:
                continue  # the same surface seen again
            later = np.hypot(pts[j + 1 :, 0] - p[0], pts[j + 1 :, 1] - p[1])
            if best is None:
                best = len(clusters)
                clusters.append(np.zeros((0, 2)))
                column = np.full(n, np.inf)
                column[j + 1 :] = later
                raw = np.column_stack([raw, column])
                near_rows = [row + [False] for row in near_rows]
            else:
                raw[j + 1 :, best] = np.minimum(raw[j + 1 :, best], later)
            added.setdefault(best, []).append(p)
        for c, hits in added.items():
            clusters[c] = np.vstack([clusters[c], hits])
        return HitClusters(tuple(clusters), self.join_distance, self.resolution), set(added)
