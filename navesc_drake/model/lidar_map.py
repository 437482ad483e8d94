"""The lidar's map rule: which hits are one obstacle, and which fits of them enter the map.

The agent holds clusters of hits, each hit with the position it was seen from; a cluster is meant to be
one obstacle, and its accepted fit one map entry. What the rule assumes of the world: the obstacles are
convex, pairwise disjoint discs or ellipses (spheres in space), and a beam travels through free space up to its return. A
false split costs little (the parts merge once their union shows it is one obstacle); a false merge is
for good (clusters never split). The tests lean that way. sigma is the range noise ``noise_std``, s the
size of what is tested (half the hits' diameter, or a fit's mean semi-axis).

**Seen again.** A hit is not new when its beam passes within ``resolution`` (1 cm) of a held hit lying
within 1 cm + 5 sigma of it along the beam: the same surface seen again. The test reads the beam's line,
not its noisy range, so it keeps or drops a hit whatever the hit's range error (a test on the distance
between hits keeps the hits that the noise moved away from the held ones, and inflates every fit's
residuals: measured, 1.4 sigma^2 a hit on a disc). A scan with no new hit changes nothing (one k-d tree
query); neither does a piece (below) with none.

**Segments.** A scan's obstacle hits, in beam order, are cut wherever a beam between two returned no
obstacle (the wall, or nothing within range), or two consecutive hits lie farther apart than the
breakpoint distance D(r) = r sin(dphi) / sin(10 deg) + 3 sqrt(2) sigma (r the larger range, dphi the
angle between beams): the spacing of hits on a surface seen up to 80 degrees from its normal, plus the
noise of two ranges (the adaptive breakpoint of Borges & Aldon 2004, lambda - dphi = 10 deg). A segment
that is not one obstacle by the weak test below is split at its largest jump, again until every piece
is (one or two hits always are): two obstacles side by side, or one behind another, in one run of beams.

**One obstacle.** A set of hits (with where each was seen from) is one obstacle when

1. no beam enters its convex hull shrunk by 8 sigma + 1e-3 s: neither a hit's own beam (from where it
   was seen to it) nor a free beam of the scan being placed (to its return, or to ``max_range``). The
   hull of points on a convex obstacle's boundary lies inside the obstacle, and no beam crosses an
   obstacle before its return. Two obstacles' hits span the gap between them: a beam through the gap,
   or to the far one (one behind the other, or the inner flanks of two side by side), enters their hull;
2. and, where none of the clusters it comes from has an accepted fit (the *weak* test: nothing shows
   two), with four hits or more, the residuals of its ellipse fit (six hits or more; else its circle
   fit), refined to the least squares of the geometric distances, are within chance: their sum of
   squares at most the chi^2 quantile at 1e-3 with N - p degrees of freedom, and the largest at most the
   normal quantile of a two-sided 1e-3 / N, in units of sigma (noise-free: of 1e-6 s). The union of two
   obstacles seen from different sides, which no beam refutes, is no one ellipse; one stray hit of the
   next obstacle, which a sum over many hits would hide, is no hit of it;
3. or, where one of them has an accepted fit (the *strong* test: the union must be shown to be one),
   the hits lie on one of those fits (the residual tests of 2. with N degrees of freedom), or have an
   accepted fit of their own (conditions 2 to 4 below), or come from two clusters whose accepted fits,
   each shrunk by 3 standard errors of its boundary (3. below), still overlap, and pass 2.: obstacles
   are disjoint, so two such entries cannot both be right (a circle standing in for an ellipse, and a
   few hits of the same ellipse that the circle does not explain). A short arc fits ellipses of many
   shapes, one of which may pass near a few hits of the next obstacle: only a shape the hits determine
   may take hits in.

**Placing a piece.** The clusters a piece *overlaps*: those holding a hit within the reach
R = 2 max_range sin(dphi) + 3 sqrt(2) sigma of one of its hits (two beams' spacing at the largest range:
a surface seen again from elsewhere puts its hits between the held ones), or whose accepted fit, grown
by R, contains one. The piece and every cluster it overlaps become one cluster if they are one obstacle
together; else it joins the nearest one it is one obstacle with; else it starts a cluster. Its new hits
join, less those whose beam sees the last one kept again. A cluster that gained hits is then merged with
each cluster it overlaps (hits within R, or inside the other's grown fit) and is one obstacle with, until
none is left: one obstacle seen from several scans, or split in one, becomes one cluster, and close
obstacles stay apart however small their gap, as far as the tests can tell them apart.

**Accepting a fit (refusing phantoms).** A cluster that gained hits is fitted again if it has no fit, was
merged, or holds 10 % more hits than at its last fit: the circle fit and, unless ``fit`` is circle and
with six hits or more, the ellipse fit, each refined (``lidar.refine``). The ellipse is tried first
where its two more parameters lower the squared residuals by more than chance would (chi^2 with two
degrees of freedom at 1e-3) and, for auto, its semi-axes differ by 5 % or more; then the circle. A fit is
accepted when

1. the cluster has at least ``min_hits`` hits, and one more than the fit's parameters (4 for a circle,
   6 for an ellipse), so that the hits can contradict it;
2. its residuals are within chance (as in One obstacle, 2.): a fit the hits do not lie on (the wrong
   model, two obstacles, or a stray hit) is refused;
3. the hits determine it: at each of 72 points of its boundary, seen or not, the standard error of the
   boundary's position (``lidar.boundary_uncertainty``, with sigma_hat = max(sigma, the residuals' own
   estimate)) is at most 1/3 (circle) or 1/4 (ellipse) of that point's distance from the centre. A short
   noisy arc fits circles of any radius; an ellipse's five parameters need more of the boundary than a
   circle's three; a thin fit must know its thickness, not only its length. A centre off the obstacle,
   or a size off by a factor two, is then a 3 (circle) or 4 (ellipse) standard-error event: the ellipse's
   errors on a short arc run to several of its first-order standard errors (measured: 3 to 5, fits of
   0.17 x 0.09 m for a 0.35 x 0.2 m ellipse), the circle's stay near one (measured on one-sided views at
   sigma = 3 cm: 1/4 left disc worlds' obstacles unmapped, 3 runs of 20 collided, with 1/3 none);
4. it leaves the observed free space free: no hit's own beam and no free beam of the scan enters the fit
   shrunk by 8 sigma + 3 SE + 1e-3 s (SE: the largest standard error of 3.): a fit on the wrong side of
   its hits, or one that reaches across space a beam has just seen empty, is refused.

A refit that is refused keeps the last accepted fit, unless a beam now crosses it (4. on the cluster's
hits and this scan): then the cluster has no fit and its entry leaves the map. A fit that only explains
the hits less well than chance (the tip of an ellipse fitted by a circle before the ellipse is
determined) stays: it still covers the obstacle, and withdrawing it would leave the robot blind there
(measured: a collision on the bundled ellipse world at sigma = 1 cm).

**In space** (n = 3) the rule is the same, its geometry n-dimensional: the beams are the Fibonacci
sphere (``lidar.sphere_directions``), and two beams are consecutive when they are neighbours of its
Delaunay triangulation (``lidar.beam_graph``), the breakpoint D(r) taken at the pair's own angle and R at
the largest. A segment is a connected part of the graph of the hits so linked; a segment that is not one
obstacle is split at the longest edge of its minimum spanning tree (a planar segment's chain is its own
tree: the same cut). The hull is the 3-D convex hull (no volume, no beam enters it); a fit is the sphere
alone (the algebraic fit on |p|^2 + D . p + F = 0, refined; four parameters, so five hits at least, and 1/3
of the reach for 3.), and the weak test of One obstacle, 2., is the sphere's. A beam sees a held hit again
within 4 cm (the gate along it stays 1 cm + 5 sigma), and a scan's new hits are thinned against every one
kept (no beam order to follow). Two exact shortcuts keep the hull test affordable (in the plane as well): a
hit's own beam that arrives at a hull vertex from outside one of its facets meets the hull at that vertex
alone, and a beam is first tried on 32 facets of the hull (the shrunk hull lies in their shrunk half-spaces).

Every number here that is not the user's (``beams``, ``max_range``, ``noise_std``, ``min_hits``,
``fit``) is a constant below, marked "our choice" with its reason.

Limits, measured on seeded random worlds of five discs and ellipses (semi-axes 0.05 to 0.45 m, aspect up
to 3, gaps 3 to 30 cm) toured at 0.35 m from every obstacle, 180 beams, 1.5 m, fit auto, 200 obstacles:
no phantom, no duplicate and none unmapped at sigma = 0, 5 mm and 1 cm (with ``min_hits`` 8 or 1; with
360 or 720 beams on 100 of them); at 2 cm 2 duplicates and 1 unmapped; at 3 cm (3 sigma is then the
half-thickness of the thinner ellipses) 5 phantoms, 7 duplicates and 7 unmapped: the tests can no longer
tell the hits of close or thin obstacles apart. With 90 beams (4 degrees) at 1 cm: 3 duplicates in 100 obstacles. Disc
worlds with circle fits: clean to 2 cm, at 3 cm 3 phantoms and 2 duplicates in 200 obstacles.
In space, on 20 seeded worlds of five spheres (radius 0.1 to 0.4 m, gaps 3 to 30 cm) toured from 12
directions at 0.35 m from every sphere, 2000 beams, 1.5 m, 100 spheres: no phantom, no duplicate and none
unmapped at sigma = 0, 5 mm and 1 cm; at 2 cm 1 duplicate, at 3 cm 5 phantoms and 6 duplicates; with 500
beams at 1 cm 1 phantom.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components, minimum_spanning_tree
from scipy.spatial import ConvexHull, QhullError, cKDTree
from scipy.special import chdtri, ndtri

from . import lidar
from .disc import DiscObstacle
from .ellipse import EllipseObstacle
from .shapes import distance, norms

__all__ = ["Cluster", "HitClusters", "LidarMapRule"]

INCIDENCE = math.radians(10.0)  # our choice: hits on one surface seen up to 80 degrees from its normal
NOISE_SPAN = 3.0  # our choice: a range error beyond 3 sigma is not noise
HULL_NOISE = 8.0  # our choice: a hit 4 sigma long under a hull edge of hits 4 sigma short (5.7 sigma together)
FLOOR = 1e-3  # our choice: the tolerances' floor, relative to the size (noise-free, far above rounding)
ALPHA = 1e-3  # our choice: each chi^2 test's false alarm rate under Gaussian range noise
TINY = 1e-6  # our choice: noise-free, a misfit counts from 1e-6 of the size (the fits round to 1e-12 m)
DETERMINED = {3: 1.0 / 3.0, 4: 1.0 / 3.0, 5: 0.25}  # our choice, per fit parameters (circle, sphere, ellipse): Accepting a fit, 3.
REFIT_GROWTH = 1.1  # our choice: a fitted cluster is fitted again with 10 % more hits (a fit moves little with fewer)
REFINED = 0.1  # our choice: a refinement stops once a step gains less than 0.1 sigma^2 (the tests cannot tell)
RESOLUTION = 0.01  # our choice: a beam within 1 cm of a held hit sees that surface again [m] ...
GATE_NOISE = 5.0  # our choice: ... if the hit lies within 1 cm + 5 sigma of it along the beam (5 sigma: never missed)
# our choice: in space a beam within 4 cm of a held hit sees that surface again (the gate along the beam stays
# 1 cm + 5 sigma): a scan at 1 m puts its hits 4 to 7 cm apart (2000 beams), and a sphere of 0.25 m then holds
# some hundreds of hits (its area over a cell of 4 cm), not the thousands of 1 cm, whose hull tests cost N^2
SPACE_RESOLUTION = 0.04
CULL_DIRECTIONS = 32  # our choice: a beam is first tried on 32 facets of a hull (in space, normals ~40 degrees apart)
ROUND_RATIO = 1.05  # auto: semi-axes within 5 % of each other give the circle fit (``detection.Lidar``)


@dataclasses.dataclass(frozen=True)
class Cluster:
    """The hits of one obstacle, where each was seen from, and the fit accepted last (None: none yet)."""

    points: np.ndarray  # (N, n)
    origins: np.ndarray  # (N, n) the robot's position at each hit's scan
    fit: object = None  # DiscObstacle or EllipseObstacle, not inflated
    fit_error: float = 0.0  # the standard error of the fit's boundary when it was accepted [m]
    fitted: int = 0  # the hits it held when it was last fitted


class HitClusters:
    """The clusters the agent holds; immutable (``LidarMapRule.update`` returns a new one). A k-d tree of
    every held hit answers, once built, whether a scan sees anything new."""

    def __init__(self, clusters: tuple = ()):
        self.clusters = tuple(clusters)
        self._tree = None

    def __len__(self) -> int:
        return len(self.clusters)

    def new_hits(self, points: np.ndarray, directions: np.ndarray, resolution: float, gate: float) -> np.ndarray:
        """Whether each hit is new: no held hit lies within ``resolution`` of its beam's line and within
        ``gate`` of it along the beam (``_seen_pairs``)."""
        if not self.clusters:
            return np.ones(len(points), dtype=bool)
        if self._tree is None:
            self._tree = cKDTree(np.vstack([c.points for c in self.clusters]))
        near = self._tree.query_ball_point(points, math.hypot(resolution, gate))
        counts = np.fromiter((len(i) for i in near), dtype=int, count=len(near))
        if not counts.any():
            return np.ones(len(points), dtype=bool)
        hit = np.repeat(np.arange(len(points)), counts)  # every (hit, held hit near it) pair
        held = self._tree.data[np.concatenate(near).astype(int)]
        seen = _seen_pairs(held, points[hit], directions[hit], resolution, gate)
        return np.bincount(hit, weights=seen, minlength=len(points)) == 0


def _seen_pairs(held: np.ndarray, points: np.ndarray, directions: np.ndarray, resolution: float, gate: float):
    """Whether each held hit (row of ``held``) is seen again by the beam (row of ``directions``) of its hit
    (row of ``points``; one row serves every held hit): the beam passes within ``resolution`` of it, and
    it lies within ``gate`` of the hit along the beam, the same surface seen again. The test reads the
    beam's line and not its noisy range, so that it keeps a hit whatever its range error (a test on the
    distance between hits would keep the hits that the noise moved away from the held ones, and inflate
    the residuals of every fit)."""
    d = held - points
    along = np.einsum("ij,ij->i", d, directions)
    if d.shape[1] == 2:
        lateral = np.abs(d[:, 0] * directions[:, 1] - d[:, 1] * directions[:, 0])
    else:  # |d - (d . u) u|, the distance from the held hit to the beam's line
        lateral = norms(d - along[:, None] * directions)
    return (lateral <= resolution) & (np.abs(along) <= gate)


def _extent(points: np.ndarray) -> float:
    """Half the diameter of a set of points, at most (its largest distance from the mean)."""
    return float(norms(points - points.mean(axis=0)).max()) if len(points) else 0.0


def _mean_semi_axis(shape) -> float:
    return 0.5 * (shape.bounding_radius + shape.inradius)


def _enter_hull(hull, erosion: float, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """Whether each segment start -> end passes through the convex hull (scipy's, in R^n: facets
    n_k . p + b_k <= 0 inside, n_k outward and unit; in the plane its edges) shrunk by ``erosion``: Cyrus-Beck,
    the segment's parameter interval inside every facet's half-space. The segments are first tried on a few
    of the facets (for each of ``CULL_DIRECTIONS`` beam directions the facet whose normal is nearest it): the
    shrunk hull lies inside their shrunk half-spaces, so a segment that misses those misses it; the others
    are tried on every facet."""
    normals, offsets = hull.equations[:, :-1], -hull.equations[:, -1] - erosion
    pick = np.unique(np.argmax(normals @ lidar.directions(CULL_DIRECTIONS, normals.shape[1]).T, axis=0))
    out = _cyrus_beck(normals[pick], offsets[pick], starts, ends)
    if out.any():
        out[out] = _cyrus_beck(normals, offsets, starts[out], ends[out])
    return out


def _beams(origins: np.ndarray, points: np.ndarray, scan: lidar.Scan) -> tuple[np.ndarray, np.ndarray]:
    """(starts, ends) of the hits' own beams (origin -> hit) and of every free beam of ``scan``."""
    starts = np.vstack([origins, np.broadcast_to(scan.origin, (len(scan.ranges), points.shape[1]))])
    return starts, np.vstack([points, scan.free_ends])


def _cyrus_beck(normals: np.ndarray, offsets: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """Whether each segment start -> end has a part of positive length in {p : n_k . p <= offsets_k, all k}:
    the parameter interval [lo, hi] of t in [0, 1] inside every half-space."""
    num = offsets[None, :] - starts @ normals.T  # inside where num - t den >= 0
    den = (ends - starts) @ normals.T
    with np.errstate(divide="ignore", invalid="ignore"):
        bound = num / den
    lo = np.max(np.where(den < 0, bound, -np.inf), axis=1, initial=0.0)
    hi = np.min(np.where(den > 0, bound, np.inf), axis=1, initial=1.0)
    parallel_out = np.any((den == 0) & (num < 0), axis=1)
    return (lo < hi) & ~parallel_out


def _through_hull(hull, origins: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Whether each hit's own beam (origin -> hit, the hits the hull's points) may pass through the hull's
    inside: every hit that is no vertex of the hull, and each vertex h whose beam u = h - o arrives from
    inside every facet at h (n_k . u >= 0). Where a facet at h faces the beam (n_k . u < 0), h - eps u lies
    outside the hull for every eps > 0; the segment's part in the convex hull is an interval ending at h,
    so it is h alone, and the segment enters no shrunk hull: the exact test need not look at it."""
    u = points - origins
    facing = np.full(len(points), np.inf)
    for v in hull.simplices.T:  # each facet's vertices, column by column
        np.minimum.at(facing, v, np.einsum("ij,ij->i", hull.equations[:, :-1], u[v]))
    return ~(facing < 0.0)


@dataclasses.dataclass(frozen=True)
class LidarMapRule:
    """The map rule of one lidar (see the module docstring): its numbers, and ``update``.

    Args:
        beams: beams per scan.
        max_range: the range beyond which a beam returns nothing [m].
        noise_std: the range noise sigma [m] (the sensor's specification, known to the agent).
        min_hits: hits a cluster needs before its fit may enter the map.
        fit: circle, ellipse or auto (in space: the sphere, whatever it says).
        resolution: a hit whose beam passes this close to a held hit sees it again [m] (``_seen_pairs``).
        dimension: 2 (the plane) or 3 (space: the beams of ``lidar.sphere_directions``, sphere fits).

    Float only: the fits and tests are numpy (the map's shapes, once accepted, are scalar-generic).
    """

    beams: int
    max_range: float
    noise_std: float = 0.0
    min_hits: int = 8
    fit: str = "auto"
    resolution: float = RESOLUTION
    dimension: int = 2

    @classmethod
    def of(cls, detection, dimension: int = 2) -> "LidarMapRule":
        """The rule of a ``model.detection.Lidar`` in R^dimension."""
        return cls(detection.beams, detection.max_range, detection.noise_std, detection.min_hits, detection.fit,
                   RESOLUTION if dimension == 2 else SPACE_RESOLUTION, dimension)

    @property
    def sphere_params(self) -> int:
        """The parameters of the ball fit: 3 for a circle (c, r), 4 for a sphere."""
        return self.dimension + 1

    @property
    def gate(self) -> float:
        """How far along a beam a held hit may lie from its hit and still be the same surface [m]."""
        return (self.resolution if self.dimension == 2 else RESOLUTION) + GATE_NOISE * self.noise_std

    @property
    def _two_ranges(self) -> float:
        """The noise of two ranges, 3 sqrt(2) sigma [m]."""
        return NOISE_SPAN * math.sqrt(2.0) * self.noise_std

    def breakpoint(self, r, dphi=None):
        """D(r): the largest spacing of consecutive hits on one surface at range r [m], for beams ``dphi``
        apart (an array in space: each pair of neighbours' angle; default: 2 pi / beams, the plane's)."""
        if dphi is None:
            spacing = math.sin(min(2.0 * math.pi / self.beams, 0.5 * math.pi))
        else:
            spacing = np.sin(np.minimum(dphi, 0.5 * math.pi))
        return r * spacing / math.sin(INCIDENCE) + self._two_ranges

    @property
    def beam_step(self) -> float:
        """The angle between neighbouring beams [rad]: 2 pi / beams in the plane; in space the largest
        between neighbours of the Fibonacci sphere (``lidar.beam_graph``)."""
        return 2.0 * math.pi / self.beams if self.dimension == 2 else float(lidar.beam_graph(self.beams)[1].max())

    @property
    def reach(self) -> float:
        """How near a hit must come to a cluster's hits, or its fit, to overlap it [m]: two beams' spacing
        at ``max_range`` (seen face on) and the noise of two ranges; a surface seen again from elsewhere
        puts its hits between the held ones."""
        return 2.0 * self.max_range * math.sin(min(self.beam_step, 0.5 * math.pi)) + self._two_ranges

    def links(self, scan: lidar.Scan) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """In space: (i, j, |p_j - p_i|) for each pair of the scan's hits (indices into ``scan.points``) on
        neighbouring beams (``lidar.beam_graph``) that lie on one surface: at most the breakpoint D(r)
        apart, r the larger range and dphi the pair's own angle."""
        beams, pts = scan.hit_beams, scan.points
        edges, angles = lidar.beam_graph(len(scan.ranges))
        index = np.full(len(scan.ranges), -1)
        index[beams] = np.arange(len(beams))
        both = (index[edges[:, 0]] >= 0) & (index[edges[:, 1]] >= 0)
        i, j = index[edges[both, 0]], index[edges[both, 1]]
        r = np.maximum(scan.ranges[beams[i]], scan.ranges[beams[j]])
        step = norms(pts[j] - pts[i])
        ok = step <= self.breakpoint(np.clip(r, 0.0, self.max_range), angles[both])
        return i[ok], j[ok], step[ok]

    def segments(self, scan: lidar.Scan, links=None) -> list[np.ndarray]:
        """The scan's hits (indices into ``scan.points``) in runs of consecutive beams on one surface
        (the run across beam 0 joined); in space the connected parts of the graph of ``links``."""
        beams = scan.hit_beams
        if len(beams) == 0:
            return []
        if scan.dimension != 2:
            n = len(beams)
            i, j, _ = self.links(scan) if links is None else links
            parts, label = connected_components(coo_matrix((np.ones(len(i)), (i, j)), shape=(n, n)), directed=False)
            return [np.flatnonzero(label == k) for k in range(parts)]
        pts = scan.points
        r = np.maximum(scan.ranges[beams], np.roll(scan.ranges[beams], -1))
        step = norms(np.roll(pts, -1, axis=0) - pts)
        linked = (np.roll(beams, -1) - beams) % len(scan.ranges) == 1
        linked &= step <= self.breakpoint(np.clip(r, 0.0, self.max_range))
        if len(beams) == 1 or linked.all():
            return [np.arange(len(beams))]
        start = int(np.flatnonzero(~linked)[-1]) + 1  # a run begins after each break
        order = np.roll(np.arange(len(beams)), -start)
        cuts = np.flatnonzero(~linked[order]) + 1
        return [piece for piece in np.split(order, cuts) if len(piece)]

    def one_obstacle(self, points: np.ndarray, origins: np.ndarray, scan: lidar.Scan, fits=()) -> bool:
        """Whether the hits (seen from ``origins``) are one convex obstacle, given the free beams of
        ``scan`` (module docstring, One obstacle). ``fits``: the accepted (fit, standard error) of the
        clusters the hits come from. Without any, the hits are one obstacle unless something shows two (a
        beam in their hull; with four hits or more, the residuals of one ellipse, or below six hits of one
        circle). With one, they must also be shown to be one: lie on one of those fits within the noise,
        have an accepted fit of their own (``accept``'s conditions 2 to 4), or come from two clusters
        whose fits overlap beyond their uncertainty (obstacles are disjoint: two such entries cannot
        both be right) with nothing showing two. A false split costs little (the parts merge once their
        union shows it is one), a false merge is for good."""
        if len(points) < 3:
            return True
        if self._hull_entered(points, origins, scan):
            return False
        fits = [(f, se) for f, se in fits if f is not None]
        if fits and (any(self._explains(f, points, 0) for f, _ in fits) or self._fit(points, origins, scan)):
            return True
        if fits and not any(self._overlap(a, b) for i, a in enumerate(fits) for b in fits[i + 1:]):
            return False
        if len(points) < self.sphere_params + 1:
            return True
        ellipse = self._ellipse(points) if self.dimension == 2 else None
        if ellipse is not None:
            return self._explains(ellipse, points, 5)
        return self._explains(self._ball(points), points, self.sphere_params)

    def _overlap(self, a: tuple, b: tuple, samples: int = 71) -> bool:
        """Whether two accepted (fit, standard error), each shrunk by 3 SE + 1e-3 of its size, overlap: a
        centre, or one of ``samples`` boundary points of one, inside the other."""
        shrunk = []
        for fit, se in (a, b):
            margin = NOISE_SPAN * se + FLOOR * _mean_semi_axis(fit)
            if fit.inradius <= margin:
                return False
            shrunk.append(fit.inflated(-margin))
        for one, other in (shrunk, shrunk[::-1]):
            pts = np.vstack([lidar.boundary_points(one, samples), np.asarray(one.center)[None, :]])
            if np.any(np.asarray(other.beta(*pts.T)) < 0.0):
                return True
        return False

    def _hull_entered(self, points: np.ndarray, origins: np.ndarray, scan: lidar.Scan) -> bool:
        """Whether a beam (the hits' own, or a free beam of ``scan``) enters the hits' convex hull shrunk
        by 8 sigma + 1e-3 of their extent."""
        try:
            hull = ConvexHull(points)
        except (QhullError, ValueError):
            return False  # collinear (coplanar in space): no volume for a beam to enter
        erosion = HULL_NOISE * self.noise_std + FLOOR * _extent(points)
        own = _through_hull(hull, origins, points)
        return bool(_enter_hull(hull, erosion, *_beams(origins[own], points[own], scan)).any())

    def _explains(self, shape, points: np.ndarray, p: int) -> bool:
        """Whether the fit's residuals are within chance, in the noise's variance: their sum of squares at
        most the chi^2 quantile with N - p degrees of freedom at ``ALPHA``, and the largest at most the
        normal quantile of a two-sided ``ALPHA`` / N (one stray hit of another obstacle, which a sum over
        many hits would hide)."""
        r = lidar.residuals(shape, points)
        variance = self._variance(shape)
        largest = ndtri(1.0 - 0.5 * ALPHA / len(points))
        return bool(np.sum(r * r) <= chdtri(len(points) - p, ALPHA) * variance
                    and np.max(np.abs(r)) <= largest * math.sqrt(variance))

    def accept(self, points: np.ndarray, origins: np.ndarray, scan: lidar.Scan):
        """(the fit of a cluster's hits that the rule accepts, the standard error of its boundary), or None
        (module docstring, Accepting a fit)."""
        if len(points) < max(self.min_hits, self.sphere_params + 1):
            return None
        return self._fit(points, origins, scan)

    def _fit(self, points: np.ndarray, origins: np.ndarray, scan: lidar.Scan):
        """``accept`` without its count of hits (at least the ball's parameters and one)."""
        ball = self._ball(points)
        candidates = [(ball, self.sphere_params)]  # in space the sphere only
        ellipse = self._ellipse(points) if self.dimension == 2 and self.fit != "circle" else None
        if ellipse is not None:
            round_ = max(ellipse.semi_axes) <= ROUND_RATIO * min(ellipse.semi_axes)
            if not (self.fit == "auto" and round_) and self._better(ellipse, ball, points):
                candidates.insert(0, (ellipse, 5))
        for shape, p in candidates:
            se = self._plausible(shape, p, points, origins, scan)
            if se is not None:
                return shape, se
        return None

    def _ball(self, points: np.ndarray):
        """The circle (in space the sphere) fit of the hits, refined (``lidar.fit_sphere``, ``lidar.refine``)."""
        ball = DiscObstacle(*lidar.fit_sphere(points))
        return lidar.refine(ball, points, REFINED * self._variance(ball))

    def _ellipse(self, points: np.ndarray):
        """The ellipse fit of six hits or more, refined; None for fewer, or where the conic is no ellipse."""
        e = lidar.fit_ellipse(points) if len(points) >= 6 else None
        if e is None:
            return None
        ellipse = EllipseObstacle(*e)
        return lidar.refine(ellipse, points, REFINED * self._variance(ellipse))

    def _variance(self, shape) -> float:
        """sigma^2, and for noise-free ranges the floor (TINY x size)^2."""
        return self.noise_std**2 + (TINY * _mean_semi_axis(shape)) ** 2

    def _better(self, ellipse, circle, points: np.ndarray) -> bool:
        """Whether the ellipse's two parameters more than the circle's lower the squared residuals by more
        than chance would (chi^2 with 2 degrees of freedom at ``ALPHA``, in the noise's variance)."""
        gain = float(np.sum(lidar.residuals(circle, points) ** 2) - np.sum(lidar.residuals(ellipse, points) ** 2))
        return gain > chdtri(2, ALPHA) * self._variance(circle)

    def _plausible(self, shape, p: int, points: np.ndarray, origins: np.ndarray, scan: lidar.Scan):
        """Conditions 2 to 4 of accepting a fit: the standard error of its boundary if they hold, else None."""
        n, size = len(points), _mean_semi_axis(shape)
        if not (np.isfinite(size) and size > 0):
            return None
        if not self._explains(shape, points, p):
            return None
        rss = float(np.sum(lidar.residuals(shape, points) ** 2))
        outline, errors = lidar.boundary_uncertainty(shape, points, max(self.noise_std, math.sqrt(rss / (n - p))))
        reach = norms(outline - np.asarray(shape.center))  # each boundary point's distance from the centre
        if not np.all(errors <= DETERMINED[p] * reach):
            return None
        se = float(errors.max())
        return None if self._crosses_free_space(shape, se, points, origins, scan) else se

    def _crosses_free_space(self, shape, se: float, points: np.ndarray, origins: np.ndarray, scan: lidar.Scan) -> bool:
        """Whether a beam (a hit's own, or a free beam of ``scan``) enters the fit shrunk by
        8 sigma + 3 se + 1e-3 of its size (no inside left: no)."""
        margin = HULL_NOISE * self.noise_std + NOISE_SPAN * se + FLOOR * _mean_semi_axis(shape)
        if shape.inradius <= margin:
            return False
        return bool(shape.inflated(-margin).segments_meet(*_beams(origins, points, scan)).any())

    def update(self, clusters: HitClusters, scan: lidar.Scan):
        """The clusters after ``scan``, and (for each new cluster the indices of the old clusters it holds,
        the indices of the clusters that changed); (``clusters``, None) when the scan adds no hit.

        The rule of the module docstring: segments, split into obstacles; each piece with a new hit placed
        in order; the clusters that gained hits merged with those they overlap and are one obstacle with;
        every cluster that changed fitted again, its fit replaced where the new one is accepted."""
        pts = scan.points
        finite = np.isfinite(pts).all(axis=1)
        if not finite.any():
            return clusters, None
        new = finite.copy()
        new[finite] = clusters.new_hits(pts[finite], scan.directions[scan.hit_beams[finite]], self.resolution,
                                        self.gate)
        if not new.any():
            return clusters, None
        work = [_Work(c.points, c.origins, (c.fit, c.fit_error), {i}, c.fitted) for i, c in enumerate(clusters.clusters)]
        links = self.links(scan) if scan.dimension != 2 else None
        for segment in self.segments(scan, links):
            segment = segment[finite[segment]]
            if not new[segment].any():
                continue
            for piece in self._split(segment, pts, scan, links):
                if new[piece].any():
                    self._place(work, pts[piece], new[piece], scan, scan.directions[scan.hit_beams[piece]])
        self._merge(work, scan)
        out, sources, changed = [], [], set()
        for i, w in enumerate(work):
            fit, fitted = (w.fit, w.fit_error), w.fitted
            if w.changed:
                changed.add(i)
                if w.fit is None or len(w.sources) > 1 or len(w.points) >= REFIT_GROWTH * w.fitted:
                    fit, fitted = self._refit(w, scan), len(w.points)
            out.append(Cluster(w.points, w.origins, *fit, fitted))
            sources.append(tuple(sorted(w.sources)))
        return HitClusters(out), (tuple(sources), changed)

    def _refit(self, w: "_Work", scan: lidar.Scan) -> tuple:
        """(fit, standard error) of a cluster that changed: its new fit if accepted; else its last one,
        unless a beam now crosses it (condition 4 on its hits and this scan): then none, and its entry
        leaves the map. A last fit that only explains the hits less well than the noise would (the
        tip of an ellipse fitted by a circle before the ellipse was determined) stays: it still covers
        the obstacle, and an entry withdrawn for it would leave the robot blind there."""
        accepted = self.accept(w.points, w.origins, scan)
        if accepted is not None:
            return accepted
        if w.fit is not None and not self._crosses_free_space(w.fit, w.fit_error, w.points, w.origins, scan):
            return w.fit, w.fit_error
        return None, 0.0

    def _split(self, piece: np.ndarray, pts: np.ndarray, scan: lidar.Scan, links=None) -> list[np.ndarray]:
        """``piece`` (hit indices in beam order) split at its largest jump until every part is one obstacle;
        in space at the longest edge of the minimum spanning tree of its ``links`` (the chain of a planar
        segment is its own spanning tree: the same cut)."""
        origins = np.broadcast_to(scan.origin, (len(piece), pts.shape[1]))
        if len(piece) < 3 or self.one_obstacle(pts[piece], origins, scan):
            return [piece]
        if links is not None:
            local = np.full(len(pts), -1)
            local[piece] = np.arange(len(piece))
            i, j, step = links
            inside = (local[i] >= 0) & (local[j] >= 0)
            n = len(piece)
            # a zero weight would be no edge to scipy: the tree is the same with every weight raised by a floor
            graph = coo_matrix((step[inside] + FLOOR * self.resolution, (local[i[inside]], local[j[inside]])), shape=(n, n))
            tree = minimum_spanning_tree(graph).tocoo()
            if tree.nnz == 0:
                return [piece]
            keep = np.arange(tree.nnz) != int(np.argmax(tree.data))
            cut = coo_matrix((np.ones(int(keep.sum())), (tree.row[keep], tree.col[keep])), shape=(n, n))
            _, label = connected_components(cut, directed=False)
            parts = [piece[label == k] for k in range(label.max() + 1)]
            return [q for part in parts for q in self._split(part, pts, scan, links)]
        jumps = norms(np.diff(pts[piece], axis=0))
        cut = int(np.argmax(jumps)) + 1
        return self._split(piece[:cut], pts, scan) + self._split(piece[cut:], pts, scan)

    def _overlapping(self, work: list, points: np.ndarray, skip: int = -1) -> list[int]:
        """The clusters that ``points`` overlap (a hit within ``reach`` of a held hit, or inside the fit
        grown by ``reach``), nearest first."""
        reach, found = self.reach, []
        centre, extent = points.mean(axis=0), _extent(points)
        for i, w in enumerate(work):
            if i == skip:
                continue
            if distance(w.centre, centre) > w.extent + extent + reach:
                if w.fit is None or distance(w.fit.center, centre) > w.fit.bounding_radius + extent + reach:
                    continue  # too far for either test
            d = w.nearest(points)
            inside = w.fit is not None and bool(np.any(w.fit.inflated(reach).beta(*points.T) <= 0))
            if d <= reach or inside:
                found.append((d, i))
        return [i for _, i in sorted(found)]

    def _place(self, work: list, points: np.ndarray, new: np.ndarray, scan: lidar.Scan, directions) -> None:
        """One piece of a scan into the clusters (module docstring, Placing a piece)."""
        n = points.shape[1]
        piece = _Work(points, np.broadcast_to(scan.origin, (len(points), n)), (None, 0.0), set())
        added = _thinned(points[new], directions[new], self.resolution, self.gate, self.dimension != 2)
        added_origins = np.broadcast_to(scan.origin, (len(added), n))
        candidates = self._overlapping(work, points)
        if len(candidates) > 1 and self._one(scan, [piece] + [work[c] for c in candidates]):
            keep = min(candidates)
            for c in sorted(candidates, reverse=True):
                if c != keep:
                    work[keep].absorb(work.pop(c))
            work[keep].add(added, added_origins)
            return
        for c in candidates:
            if self._one(scan, [piece, work[c]]):
                work[c].add(added, added_origins)
                return
        work.append(_Work(np.zeros((0, n)), np.zeros((0, n)), (None, 0.0), set()))
        work[-1].add(added, added_origins)

    def _merge(self, work: list, scan: lidar.Scan) -> None:
        """Merge every changed cluster with each cluster it overlaps and is one obstacle with, until none."""
        merged = True
        while merged:
            merged = False
            for i, w in enumerate(work):
                if not w.changed:
                    continue
                for j in self._overlapping(work, w.points, skip=i):
                    if self._one(scan, [w, work[j]]):
                        keep, gone = min(i, j), max(i, j)
                        work[keep].absorb(work.pop(gone))
                        merged = True
                        break
                if merged:
                    break

    def _one(self, scan: lidar.Scan, parts: list) -> bool:
        """Whether the hits of ``parts`` (``_Work``: clusters, or a piece with no fit) are one obstacle together."""
        return self.one_obstacle(np.vstack([w.points for w in parts]), np.vstack([w.origins for w in parts]), scan,
                                 [(w.fit, w.fit_error) for w in parts])


def _thinned(points: np.ndarray, directions: np.ndarray, resolution: float, gate: float,
             every: bool = False) -> np.ndarray:
    """One scan's new hits (in beam order) without those whose beam sees the last one kept again
    (``_seen_pairs``; with ``every``, any one kept so far: in space consecutive beams are no neighbours): a
    dense scan adds about one hit per ``resolution`` of surface."""
    keep = []
    for p, u in zip(points, directions):
        held = np.array(keep if every else keep[-1:])
        if not keep or not _seen_pairs(held, p[None, :], u[None, :], resolution, gate).any():
            keep.append(p)
    return np.array(keep).reshape(-1, points.shape[1])


class _Work:
    """A cluster being updated during one scan (mutable, private to ``LidarMapRule.update``)."""

    def __init__(self, points, origins, fit: tuple, sources: set, fitted: int = 0):
        self.points, self.origins, self.sources, self.changed, self.fitted = points, origins, sources, False, fitted
        self.fit, self.fit_error = fit
        self._bounds()

    def _bounds(self) -> None:
        self.centre = self.points.mean(axis=0) if len(self.points) else np.zeros(self.points.shape[1])
        self.extent = _extent(self.points)
        self._tree = None

    def nearest(self, points: np.ndarray) -> float:
        """The least distance from ``points`` to a hit of this cluster."""
        if self._tree is None:
            self._tree = cKDTree(self.points)
        return float(self._tree.query(points, k=1)[0].min())

    def add(self, points: np.ndarray, origins: np.ndarray) -> None:
        self.points = np.vstack([self.points, points])
        self.origins = np.vstack([self.origins, origins])
        self.changed = True
        self._bounds()

    def absorb(self, other: "_Work") -> None:
        """``other``'s hits and sources; the fit of the larger of the two (where it has one) until refitted."""
        if other.fit is not None and (self.fit is None or len(other.points) > len(self.points)):
            self.fit, self.fit_error = other.fit, other.fit_error
        self.sources |= other.sources
        self.add(other.points, other.origins)
