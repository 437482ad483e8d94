"""The certified clearance of a continuous path: its first contact and its least clearance, between step ends
as well as at them.

A path q(t) is known at its step ends t_0 < ... < t_n and can be evaluated anywhere between them (an
integrator's interpolant). Each clearance c_i(t) (the footprint's signed distance to shape i) changes no
faster than a bound L_j on the step [t_j, t_{j+1}]: the signed distance is 1-Lipschitz in the position, so
L_j = sup |q'| over the step, plus r sup |theta'| for a footprint that turns (r: how far its farthest
point lies from the centre). Then, on the step,

    c_i(t) >= max(c_i(t_j) - L_j (t - t_j), c_i(t_{j+1}) - L_j (t_{j+1} - t))
           >= (c_i(t_j) + c_i(t_{j+1}) - L_j (t_{j+1} - t_j)) / 2 =: b_ij,

so a step with b_ij > 0 for every shape is free of contact, whatever the path does inside it, and no
point of it is closer than b_ij. Where c_i is also known to bend down no faster than A_ij (c_i'' >= -A_ij:
the distance to a convex obstacle is a convex function of the position, so A_ij = sup |q''| for a point
robot; the wall's distance bends the other way, by at most |q'|^2 / rho at a distance rho from its
centre), the step's least value is also at least min(c_i(t_j), c_i(t_{j+1})) - A_ij h_j^2 / 8, which
tightens much faster as the step is halved: the least clearance is then found within ``tol`` after a few
halvings near each approach, not after tens. ``search`` halves the steps that this does not clear (branch and bound on
the evaluated path) until each is cleared, or a contact is found (some c_i <= 0 at a point: the first
crossing is then located by Brent's method between that point and the free point before it), or (for
the least clearance) until every part of the path is known to lie within ``tol`` of the least value
found. A crossing and recrossing within one step, which a sign test at step ends misses (a thin obstacle,
a grazing pass), is found this way.

``speed_bounds`` gives sup |x'| over each step of a piecewise polynomial from its values at equally
spaced points of the step (and ``acceleration_bounds`` sup |x''|): the polynomial's derivative in the
Bernstein basis, whose coefficients bound it (the convex hull property). Pure numpy.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
from scipy.optimize import brentq

__all__ = ["ClearanceSearch", "acceleration_bounds", "bernstein_derivative_matrix", "point_bending", "search",
           "speed_bounds"]

TOUCH_M = 1e-10  # our choice: a part of a step whose bound b falls short of 0 by less than this is not
# halved further (a grazing contact within 1e-10 m counts as no contact: below the integrator's accuracy)
MAX_ROUNDS = 80  # our choice: at most 80 halvings of a step (2^-80 of it: far below any time resolution)
MAX_PARTS = 200_000  # our choice: parts halved in one round; beyond, the bounds cannot clear the path (an
# interpolant whose pieces' gap J exceeds the clearance: halving shrinks L h, never J), and the search stops


@dataclasses.dataclass(frozen=True)
class ClearanceSearch:
    """What ``search`` found on [t_0, t_n].

    Attributes:
        contact: (time, row) of the first crossing c_row(t) = 0 from free space, or None.
        minimum: (rows,) the least clearance of each row found (up to the contact, if there is one), each
            within ``tol`` of the row's true least value when the search was asked for it.
        argmin: (rows,) the time of each row's least clearance.
        evaluations: how many points of the path were evaluated beyond the step ends.
    """

    contact: tuple[float, int] | None
    minimum: np.ndarray
    argmin: np.ndarray
    evaluations: int


@functools.lru_cache(maxsize=None)
def bernstein_derivative_matrix(degree: int) -> np.ndarray:
    """D (degree x degree + 1): for a polynomial of ``degree`` on [0, 1] with values v at s_j = j / degree,
    D @ v are the Bernstein coefficients of its derivative d/ds (so each |(D @ v)_k| / h bounds d/dt
    on a step of length h)."""
    s = np.linspace(0.0, 1.0, degree + 1)
    basis = np.array([[math.comb(degree, k) * sj**k * (1 - sj) ** (degree - k) for k in range(degree + 1)]
                      for sj in s])
    coefficients = np.linalg.inv(basis)  # values -> Bernstein coefficients
    D = degree * (coefficients[1:] - coefficients[:-1])
    D.flags.writeable = False
    return D


def speed_bounds(values: np.ndarray, h: np.ndarray) -> np.ndarray:
    """sup |x'(t)| over each step of a piecewise polynomial.

    Args:
        values: (m, degree + 1, d) the polynomial of each of m steps at degree + 1 equally spaced points
            of its step, both ends included; d the coordinates whose speed is bounded together (the norm).
        h: (m,) the step lengths.
    Returns:
        (m,) bounds: the largest norm of the derivative's Bernstein coefficients, over h.
    """
    values = np.asarray(values, dtype=float)
    D = bernstein_derivative_matrix(values.shape[1] - 1)
    control = np.einsum("kj,mjd->mkd", D, values)  # (m, degree, d)
    return np.max(np.linalg.norm(control, axis=2), axis=1) / np.maximum(np.asarray(h, dtype=float), 1e-300)


def acceleration_bounds(values: np.ndarray, h: np.ndarray) -> np.ndarray:
    """sup |x''(t)| over each step of a piecewise polynomial (``values`` and ``h`` as for ``speed_bounds``):
    the largest norm of the second derivative's Bernstein coefficients, over h^2."""
    values = np.asarray(values, dtype=float)
    degree = values.shape[1] - 1
    if degree < 2:
        return np.zeros(len(values))
    D = bernstein_derivative_matrix(degree)
    first = np.einsum("kj,mjd->mkd", D, values)  # (m, degree, d): the derivative's coefficients
    second = (degree - 1) * np.diff(first, axis=1)
    h = np.maximum(np.asarray(h, dtype=float), 1e-300)
    return np.max(np.linalg.norm(second, axis=2), axis=1) / (h * h)


def _bounds(ca, cb, L, h, J, A):
    first = 0.5 * (ca + cb - L[None, :] * h[None, :])
    if A is not None:
        first = np.maximum(first, np.minimum(ca, cb) - A * (h * h)[None, :] / 8.0)
    return first - J[None, :]


def search(t, c, lipschitz, clearance_at, tol: float | None = None, jumps=0.0, bending=None) -> ClearanceSearch:
    """The first contact and the least clearances of a path on [t_0, t_n].

    Args:
        t: (n + 1,) increasing step ends.
        c: (rows, n + 1) the clearances there (rows: the shapes).
        lipschitz: (n,) L_j, a bound on |c_i'| over each step (or one number for all).
        clearance_at: times (m,) -> (rows, m) the clearances at points between step ends.
        tol: find each row's least clearance within ``tol`` [m] (None: only the contact, and the least
            value among the points evaluated for it).
        jumps: (n,) how far the clearance may jump inside each step besides (an interpolant made of
            polynomials that meet with a small gap), or one number: the bound b above less the jump.
        bending: None, or ends -> (rows, m) the bounds A on c'' over steps given by their ends' clearances
            ``ends`` = (c at the start (rows, m), c at the end, the steps' indices into the n steps, their
            lengths): the second-order bound above (inf where none holds).
    Returns:
        The ClearanceSearch.
    """
    t = np.asarray(t, dtype=float)
    c = np.atleast_2d(np.asarray(c, dtype=float))
    L = np.broadcast_to(np.asarray(lipschitz, dtype=float), (len(t) - 1,)).copy()
    J = np.broadcast_to(np.asarray(jumps, dtype=float), (len(t) - 1,)).copy()
    T, C = [t], [c]  # every point evaluated
    a, b, ca, cb = t[:-1], t[1:], c[:, :-1], c[:, 1:]
    step = np.arange(len(t) - 1)  # the step each part lies in
    first = _first_contact_time(t, c)
    evaluations = 0
    for _ in range(MAX_ROUNDS):
        keep = a < first  # parts after a contact found do not matter
        a, b, ca, cb, L, J, step = a[keep], b[keep], ca[:, keep], cb[:, keep], L[keep], J[keep], step[keep]
        best = np.min(np.hstack(C), axis=1) if tol is not None and not np.isfinite(first) else None
        split = _to_split(ca, cb, L, b - a, J, None if bending is None else bending(ca, cb, step, b - a), best, tol)
        if not split.any():
            break
        if split.sum() > MAX_PARTS:
            raise RuntimeError(f"certified clearance: {int(split.sum()):,} parts of the path near t = {a[split][0]:.6g} s "
                               f"cannot be cleared (the interpolant's gap, up to {J[split].max():.3g} m, against a "
                               f"clearance of {float(np.min(ca[:, split])):.3g} m): the integration is too coarse there")
        a, b, ca, cb, L, J, step = a[split], b[split], ca[:, split], cb[:, split], L[split], J[split], step[split]
        mid = 0.5 * (a + b)
        cm = np.atleast_2d(np.asarray(clearance_at(mid), dtype=float))
        evaluations += len(mid)
        T.append(mid)
        C.append(cm)
        first = min(first, _first_contact_time(mid, cm))
        a, b = np.r_[a, mid], np.r_[mid, b]
        ca, cb = np.hstack([ca, cm]), np.hstack([cm, cb])
        L, J, step = np.r_[L, L], np.r_[J, J], np.r_[step, step]
    return _found(np.concatenate(T), np.hstack(C), first, clearance_at, evaluations)


def _to_split(ca, cb, L, h, J, A, best, tol) -> np.ndarray:
    """The parts to halve: free at both ends with a lower bound at or below 0 (a contact not ruled out), and
    with ``best`` (the least value of each row so far) those whose bound lies more than ``tol`` below it
    and that halving can still tighten."""
    lb = _bounds(ca, cb, L, h, J, A)
    free = (ca > 0).all(axis=0) & (cb > 0).all(axis=0)
    split = free & (lb.min(axis=0) <= 0) & (L * h > TOUCH_M)
    if best is not None:
        coarse = (L * h > tol) & (J < tol)
        if A is not None:
            coarse &= np.max(A, axis=0) * h * h / 8 > tol
        split |= (lb < best[:, None] - tol).any(axis=0) & coarse
    return split


def _found(T, C, first, clearance_at, evaluations) -> ClearanceSearch:
    """The ClearanceSearch of the points evaluated: the first contact located, the least values before it."""
    order = np.argsort(T, kind="stable")
    T, C = T[order], C[:, order]
    contact = None
    if np.isfinite(first):
        contact = _locate(T, C, clearance_at)
        before = T <= contact[0]
        T, C = T[before], C[:, before]
    i = np.argmin(C, axis=1)
    minimum, argmin = C[np.arange(len(C)), i], T[i]
    if contact is not None:
        minimum[contact[1]], argmin[contact[1]] = 0.0, contact[0]
    return ClearanceSearch(contact, minimum, argmin, evaluations)


def _first_contact_time(t, c) -> float:
    hit = (c <= 0).any(axis=0)
    return float(t[np.argmax(hit)]) if hit.any() else math.inf


def _locate(T, C, clearance_at) -> tuple[float, int]:
    """The first crossing: between the first point in contact and the free point before it (Brent's
    method on each row that is in contact there), the earliest root."""
    j = int(np.argmax((C <= 0).any(axis=0)))
    if j == 0:
        return float(T[0]), int(np.argmin(C[:, 0]))
    lo, hi = float(T[j - 1]), float(T[j])
    best = None
    for r in np.flatnonzero(C[:, j] <= 0):
        f = lambda s, r=r: float(np.atleast_2d(clearance_at(np.array([s])))[r, 0])  # noqa: E731
        root = brentq(f, lo, hi, xtol=1e-12, rtol=4 * np.finfo(float).eps) if f(lo) > 0 >= f(hi) else hi
        if best is None or root < best[0]:
            best = (float(root), int(r))
    return best


def point_bending(wall_radius: float | None, curvature_radii, speed: np.ndarray, accel: np.ndarray):
    """``search``'s ``bending`` for a point robot whose rows are the wall, then the obstacles, on steps with
    bounds ``speed`` on |q'| and ``accel`` on |q''|. c = d(q) has c'' = q'^T H q' + grad d . q'' with H the
    distance's Hessian: outside a convex obstacle whose boundary's radius of curvature is at least rho,
    H <= 1 / (rho + c), so c'' <= |q''| + |q'|^2 / (rho + c) (inf where c may reach 0 on the part); inside
    a disc workspace R - |q - c| is concave, so c'' <= |q''| for the wall (inf for a wall of another shape,
    ``wall_radius`` None)."""
    radii = np.asarray(list(curvature_radii), dtype=float)

    def bending(ca, cb, step, h):
        low = 0.5 * (ca[1:] + cb[1:] - speed[step][None, :] * h[None, :])  # the least c on each part, at least
        with np.errstate(divide="ignore", invalid="ignore"):
            obstacles = np.where(low > 0, accel[step][None, :] + speed[step][None, :] ** 2 / (radii[:, None] + low),
                                 np.inf)
        wall = accel[step] if wall_radius is not None else np.full(len(step), np.inf)
        return np.vstack([wall[None, :], obstacles])
    return bending
