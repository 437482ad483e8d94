"""A simulated range scanner (in the plane, or in space) and the estimation of one obstacle from its hits.

``cast`` ray-casts ``beams`` rays from the robot against the true obstacles and the wall (each shape's own
closed-form ray intersection: a ray o + r u meets the quadric (p - c)^T A (p - c) = 1 at the smallest
positive root of (u^T A u) r^2 + 2 u^T A (o - c) r + (o - c)^T A (o - c) - 1 = 0), with optional Gaussian
range noise, and returns every beam (``Scan``): its measured range, and whether it returned from an
obstacle within ``max_range``. A beam that returned nothing (or the wall) saw free space up to its range;
one that hit an obstacle saw free space up to the hit; ``Scan.points`` are the obstacle hits alone.

The beams (``directions``): in the plane, beam j at the angle 2 pi j / B; in space, the Fibonacci sphere
of B directions, z_j = 1 - (2 j + 1) / B, azimuth j pi (3 - sqrt 5) (the golden angle): deterministic,
any B, every direction's share of the sphere about 4 pi / B and no crowding at the poles (a grid of
latitude and longitude crowds them). Neighbouring beams in space are the edges of the directions' convex
hull (``beam_graph``: the spherical Delaunay triangulation), the plane's consecutive beams.

The fits of a set of hits:

* circle (in the plane) and sphere (in space): the algebraic (Kasa) fit, least squares on
  |p|^2 + D . p + F = 0 (``fit_sphere``, in R^n), centre -D / 2, radius sqrt(|D|^2 / 4 - F);
* ellipse: the direct least-squares ellipse fit (Fitzgibbon, Pilu & Fisher 1999, in the numerically
  stable form of Halir & Flusser 1998), converted to centre, semi-axes and rotation;
* auto: the ellipse fit, replaced by the circle fit when its semi-axes differ by less than 5 %.

In space the fit is the sphere's only (no ellipsoid fit); ``refine`` moves it to the least squares of its
exact geometric distances |p - c| - r, as the circle's.

How well the hits determine a fit: ``boundary_uncertainty`` propagates a range noise through the fit's
least-squares problem (first order, in the fit's geometric distance) to the standard error of the fitted
boundary's position all around it, seen and unseen. Which hits are one obstacle and
which fits enter the map is ``lidar_map``'s rule.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
from scipy.spatial import ConvexHull

from .disc import DiscObstacle
from .ellipse import EllipseObstacle
from .shapes import norms

__all__ = ["Scan", "beam_graph", "boundary_points", "boundary_uncertainty", "cast", "covering_angle", "directions",
           "fit_ellipse", "fit_sphere", "refine", "residuals", "sphere_directions"]

GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))  # the Fibonacci sphere's azimuth step [rad]
SPHERE_SAMPLES = 256  # our choice: boundary points of a sphere tested in space (about 13 degrees apart)


@functools.lru_cache(maxsize=8)
def sphere_directions(beams: int) -> np.ndarray:
    """The Fibonacci sphere of ``beams`` unit directions (B x 3): z_j = 1 - (2 j + 1) / B, azimuth
    j pi (3 - sqrt 5), for j = 0 ... B - 1 (read-only)."""
    j = np.arange(beams, dtype=float)
    z = 1.0 - (2.0 * j + 1.0) / beams
    rho = np.sqrt(np.maximum(1.0 - z * z, 0.0))
    out = np.column_stack([rho * np.cos(GOLDEN_ANGLE * j), rho * np.sin(GOLDEN_ANGLE * j), z])
    out.setflags(write=False)
    return out


def directions(beams: int, dimension: int) -> np.ndarray:
    """The beams' unit directions (B x n): in the plane beam j at the angle 2 pi j / B; in space the
    Fibonacci sphere (``sphere_directions``)."""
    if dimension == 2:
        ang = np.linspace(0.0, 2.0 * np.pi, beams, endpoint=False)
        return np.column_stack([np.cos(ang), np.sin(ang)])
    if dimension == 3:
        return sphere_directions(beams)
    raise ValueError(f"a range scanner in R^{dimension}: only the plane and space")


@functools.lru_cache(maxsize=8)
def beam_graph(beams: int) -> tuple[np.ndarray, np.ndarray]:
    """(the pairs of neighbouring beams in space (E x 2, i < j), the angle between each pair [rad]): the
    edges of the convex hull of ``sphere_directions`` (the spherical Delaunay triangulation of the
    directions: every direction's nearest neighbour among them, and the triangles that tile the sphere)."""
    d = sphere_directions(beams)
    tri = ConvexHull(d).simplices
    edges = np.sort(np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [0, 2]]]), axis=1)
    edges = np.unique(edges, axis=0)
    angles = np.arccos(np.clip(np.einsum("ij,ij->i", d[edges[:, 0]], d[edges[:, 1]]), -1.0, 1.0))
    edges.setflags(write=False)
    angles.setflags(write=False)
    return edges, angles


def covering_angle(beams: int) -> float:
    """The largest angle [rad] from a direction of space to its nearest beam (exact): attained at the
    circumcentre of a triangle of ``beam_graph`` (the vertices of the directions' spherical Voronoi
    diagram), its angle to the triangle's vertices; the outward facet normal of the hull is that centre."""
    d = sphere_directions(beams)
    hull = ConvexHull(d)
    normals = hull.equations[:, :3]
    return float(np.arccos(np.clip(np.einsum("ij,ij->i", normals, d[hull.simplices[:, 0]]), -1.0, 1.0)).max())


@dataclasses.dataclass(frozen=True)
class Scan:
    """One scan: every beam, in beam order (``directions``: in the plane beam j at angle 2 pi j / beams,
    in space the Fibonacci sphere)."""

    origin: np.ndarray  # (n,) where the scan was taken
    directions: np.ndarray  # (B, n) unit directions
    ranges: np.ndarray  # (B,) measured ranges (noise included), to an obstacle, the wall, or beyond max_range
    obstacle: np.ndarray  # (B,) bool: the beam returned from an obstacle within max_range
    max_range: float
    noise_std: float = 0.0

    @property
    def dimension(self) -> int:
        return len(self.origin)

    @property
    def hit_beams(self) -> np.ndarray:
        """The indices of the beams that returned from an obstacle, in beam order."""
        return np.flatnonzero(self.obstacle)

    @property
    def points(self) -> np.ndarray:
        """The obstacle hits (N x n), in beam order."""
        j = self.hit_beams
        return self.origin + self.ranges[j, None] * self.directions[j]

    @property
    def free_ends(self) -> np.ndarray:
        """Where each beam's free space ends (B x n): at its measured range, at most ``max_range``."""
        reach = np.clip(self.ranges, 0.0, self.max_range)
        return self.origin + reach[:, None] * self.directions


def cast(world, origin, beams: int, max_range: float, noise_std: float = 0.0, rng=None) -> Scan:
    """One scan of ``world`` from ``origin`` (360 degrees, or the whole sphere): a beam returns from an obstacle
    when the nearest shape along it is an obstacle within ``max_range`` (true range); its measured range
    carries the noise."""
    origin = np.asarray(origin, dtype=float)
    d = directions(beams, len(origin))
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
    hit = (which >= 0) & (best <= max_range)
    return Scan(origin, d, ranges, hit, float(max_range), float(noise_std))


def fit_sphere(points) -> tuple[tuple, float]:
    """Algebraic (Kasa) ball fit in R^n (the circle's in the plane): least squares on |p|^2 + D . p + F = 0
    (columns p, 1), centre c = -D / 2 and radius sqrt(|c|^2 - F) (0 where the hits give a negative square)."""
    pts = np.asarray(points, dtype=float)
    A = np.column_stack([pts, np.ones(len(pts))])
    sol, *_ = np.linalg.lstsq(A, -np.sum(pts * pts, axis=1), rcond=None)
    c = -sol[:-1] / 2.0
    return tuple(float(v) for v in c), float(math.sqrt(max(float(c @ c) - sol[-1], 0.0)))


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


def _circle_distance(params: np.ndarray, points: np.ndarray, jacobian: bool = False):
    """Distance |p - c| - r of each point to the ball (c, r) in R^n, params (c_1 ... c_n, r), positive
    outside (and its Jacobian, N x (n + 1): -(p - c)^T / |p - c|, -1)."""
    n = points.shape[1]
    d = points - params[:n]
    rho = norms(d)
    if not jacobian:
        return rho - params[n]
    with np.errstate(divide="ignore", invalid="ignore"):
        J = np.column_stack([-d / rho[:, None], -np.ones(len(rho))])
    return rho - params[n], J


def _ellipse_distance(params: np.ndarray, points: np.ndarray, jacobian: bool = False):
    """First-order (Sampson) distance of each point to the ellipse (p - c)^T [[A, B], [B, C]] (p - c) = 1,
    params (cx, cy, A, B, C): F / |grad F|, exact to first order near the boundary, and smooth in the
    parameters for every ellipse, a circle included (where a rotation angle would not be); with its
    Jacobian (N x 5)."""
    cx, cy, A, B, C = params
    ux, uy = points[:, 0] - cx, points[:, 1] - cy
    wx, wy = A * ux + B * uy, B * ux + C * uy  # grad F / 2
    F = ux * wx + uy * wy - 1.0
    g = 2.0 * np.hypot(wx, wy)
    with np.errstate(divide="ignore", invalid="ignore"):
        d = F / g
        if not jacobian:
            return d
        dF = [-2.0 * wx, -2.0 * wy, ux * ux, 2.0 * ux * uy, uy * uy]
        dw = [(-A, -B), (-B, -C), (ux, 0.0), (uy, ux), (0.0, uy)]  # d(wx, wy) / d params
        dg = [4.0 * (wx * ex + wy * ey) / g for ex, ey in dw]
        J = np.column_stack([(f * g - F * h) / (g * g) for f, h in zip(dF, dg)])
    return d, J


def _model(shape) -> tuple:
    """(the distance function of the shape's fit model, its parameters)."""
    if isinstance(shape, DiscObstacle):
        return _circle_distance, np.array([*shape.center, shape.radius], dtype=float)
    a, b, c = shape.quadric()[1]
    return _ellipse_distance, np.array([*shape.center, a, b, c], dtype=float)


def _shape(model, params: np.ndarray):
    """The shape of a model's parameters (None for a matrix that is not positive definite)."""
    if model is _circle_distance:
        return DiscObstacle(tuple(float(v) for v in params[:-1]), float(params[-1])) if params[-1] > 0 else None
    evals, evecs = np.linalg.eigh(np.array([[params[2], params[3]], [params[3], params[4]]]))
    if not np.all(evals > 0):
        return None
    axes = 1.0 / np.sqrt(evals)  # the first (smaller eigenvalue) is the major semi-axis
    return EllipseObstacle((float(params[0]), float(params[1])), (float(axes[0]), float(axes[1])),
                           float(math.atan2(evecs[1, 0], evecs[0, 0])))


def refine(shape, points, tolerance: float = 0.0, iterations: int = 30):
    """The fit moved to the least squares of its geometric distances (exact for a circle, Sampson's
    first order for an ellipse; exact for a sphere in space), by Levenberg-Marquardt from ``shape``: the algebraic fits are biased on
    a short noisy arc (measured: a direct ellipse fit of 52 hits with 2.2 times the squared residuals of
    the true ellipse), while noise-free hits keep them where they are (their residuals are rounding).

    A step solves (J^T J + lambda diag(J^T J)) dp = -J^T r and is kept only if it lowers the sum of
    squares (lambda / 10), else lambda x 10; it ends after ``iterations`` tries, or once a kept step gains
    less than ``tolerance`` or 1e-6 of the sum (our choice: well below what a test on the sum can tell).
    On a short arc the sum's valley is flat and the parameters creep along it: a caller that tests the
    sum against a noise variance gives a tenth of it as ``tolerance``."""
    pts = np.asarray(points, dtype=float)
    model, params = _model(shape)
    r, J = model(params, pts, jacobian=True)
    rss, lam = float(r @ r), 1e-3
    for _ in range(iterations):
        if not (np.isfinite(rss) and np.isfinite(J).all()) or rss == 0.0:
            break
        JtJ, g = J.T @ J, J.T @ r
        try:
            step = np.linalg.solve(JtJ + lam * np.diag(np.diag(JtJ)), -g)
        except np.linalg.LinAlgError:
            break
        trial = params + step
        r_t, J_t = model(trial, pts, jacobian=True)
        rss_t = float(r_t @ r_t)
        if not (rss_t < rss and _shape(model, trial) is not None):
            lam *= 10.0
            if lam > 1e8:
                break
            continue
        done = rss - rss_t <= max(tolerance, 1e-6 * rss)
        params, r, J, rss, lam = trial, r_t, J_t, rss_t, max(lam / 10.0, 1e-12)
        if done:
            break
    out = _shape(model, params)
    return shape if out is None else out


def residuals(shape, points) -> np.ndarray:
    """The distance of each point to the fitted boundary (positive outside): exact for a circle, to first
    order (F / |grad F|, Sampson) for an ellipse, which is what the fits' tests need near the boundary
    and costs no root-finding."""
    model, params = _model(shape)
    return model(params, np.asarray(points, dtype=float))


def boundary_points(shape, samples: int = 72) -> np.ndarray:
    """Points of a fit's boundary: ``samples`` of its outline in the plane, evenly spaced (the outline's
    last point, its first again, left out); in space the sphere's centre plus r times ``SPHERE_SAMPLES``
    Fibonacci directions."""
    if len(shape.center) == 2:
        return shape.outline(samples + 1)[:-1]
    return np.asarray(shape.center) + shape.radius * sphere_directions(SPHERE_SAMPLES)


def boundary_uncertainty(shape, points, noise_std: float, samples: int = 72) -> tuple[np.ndarray, np.ndarray]:
    """(``samples`` points of the fitted boundary (K x n; in space ``SPHERE_SAMPLES`` of them, the sphere's
    centre plus r times the Fibonacci directions), the standard error [m] of the boundary's normal
    position at each), when the hits ``points`` carry independent errors of ``noise_std`` along the
    boundary's normal; inf everywhere where the hits do not determine the fit's parameters.

    First order: the residuals r(p) of the fit's geometric distance, J = dr/dp at the hits, the parameters'
    covariance noise_std^2 (J^T J)^-1, and at each boundary point b the normal shift g(b) = dr(b)/dp, whose
    variance is g^T cov g. Circle (sphere): p = (c, r), g(b) = (-u, -1) for the outward normal u; ellipse: p = (cx, cy, A, B, C) of its matrix, which
    stays smooth as the ellipse becomes a circle. The columns are scaled to unit norm, and a J^T J with a
    condition number beyond 1e10 counts as undetermined (our choice: far beyond the conditioning of any
    fit the hits constrain, and far from rounding, about 1e-16 relative)."""
    pts = np.asarray(points, dtype=float)
    model, params = _model(shape)
    outline = boundary_points(shape, samples)
    undetermined = outline, np.full(len(outline), math.inf)
    if len(pts) < len(params) or not np.isfinite(pts).all():
        return undetermined
    J = model(params, pts, jacobian=True)[1]
    G = model(params, outline, jacobian=True)[1]
    norms = np.linalg.norm(J, axis=0)
    if not (np.isfinite(J).all() and np.all(norms > 0)):
        return undetermined
    J, G = J / norms, G / norms
    JtJ = J.T @ J
    if not np.linalg.cond(JtJ) <= 1e10:
        return undetermined
    variance = np.einsum("kj,jk->k", G, np.linalg.solve(JtJ, G.T))
    return outline, noise_std * np.sqrt(np.maximum(variance, 0.0))
