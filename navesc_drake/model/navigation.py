"""The Rimon-Koditschek navigation function (the paper's Eq. (NV) and its gradient (gradphi)).

phi(p)      = f0 / (f0^k + beta)^(1/k),
grad phi(p) = (f0^k + beta)^(-1-1/k) (beta grad f0 - f0 grad beta / k),

with beta = beta_0 prod_{i in K} beta_i over the obstacles K known to the agent. phi is 0 at the source, in
[0, 1) on the free space and 1 on its boundary. The functions here are plain arithmetic, so one code path
serves the LeafSystems (float, AutoDiffXd, Expression), the figures (numpy grids) and the tests. They hold in
R^n (n = 2 or 3, the workspace's): a point is its n coordinates (``phi_at(map, field, *p, t=t)``), and a
gradient has n components.

Unknown worlds (the paper's mecanum run): with no obstacle known the agent starts from k = 0 and
phi_0 = w f0 / (w f0 + beta_0), grad phi_0 = w (beta_0 grad f0 - f0 grad beta_0) / (w f0 + beta_0)^2, with the
paper's weight w = 0.1 (``k0_weight``); k grows at discoveries (see ``k_policy``). phi_0 is the k = 1 function
of the map with f0 scaled by w, so any w > 0 gives a navigation function of the empty map; w sets how steep
it is: near the source phi_0 ~ w f0 / beta_0(p_s), and the ESC's rate there is proportional to w.

The default is w = 1, phi_0 = f0 / (f0 + beta_0), not the paper's 0.1: with f0 = q |p - p_s|^2 and
beta_0 = R^2 - |p - c|^2 both of the workspace's scale (q of order 1), w = 1 balances the two, where w = 0.1
makes phi_0 ten times flatter at the source (the paper's robot run makes up for it with |C| = 200). On the
particle's unknown worlds with the paper's other gains, 39 runs in 100 ended short of the source with
w = 0.1, crawling on the empty map's plateau with nothing discovered; with w = 1, none. A field far from
q = 1 wants w of order 1 / q. The paper's scenarios state w = 0.1 where they start from k = 0.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
import pydrake.math as dmath
from pydrake.symbolic import Expression, if_then_else

from .disc import DiscWorkspace
from .scalar import FLOATS
from .shapes import QuadricStack, product_and_gradient

__all__ = [
    "K0_WEIGHT", "ObstacleMap", "grad_phi_at", "phi_and_gradient", "phi_at", "phi_field", "phi_from_f0", "phi_gap",
    "phi_value",
]


K0_WEIGHT = 1.0  # our choice: phi_0 = f0 / (f0 + beta_0), the k = 1 function of the empty map (the paper's
# w = 0.1 is ten times flatter at the source; see the module's docstring), ObstacleMap.k0_weight's default


@dataclasses.dataclass(frozen=True)
class ObstacleMap:
    """What the agent knows: the workspace, the obstacles in K, and the order k > 0.

    Immutable; a NavigationFunction holds one in its Context and a map update replaces it whole.
    """

    workspace: DiscWorkspace
    obstacles: tuple  # DiscObstacle | EllipseObstacle, the set K
    k: float
    # Bumpless transfer: the measurement fed to the high-pass filter is its signal (phi, or the barrier's
    # psi of it) minus the offset, which accumulates that signal's jump at the robot at each map update (0
    # for a map that never changes).
    offset: float = 0.0
    # phi_0's weight w while k = 0 (the paper's is 0.1)
    k0_weight: float = K0_WEIGHT

    def shapes(self):
        """The workspace and the obstacles of K, in the order beta multiplies them."""
        return (self.workspace,) + tuple(self.obstacles)

    @property
    def dimension(self) -> int:
        return len(self.workspace.center)

    def beta(self, *p):
        """beta = beta_0 prod_{i in K} beta_i at the point p, scalar-generic."""
        return product_and_gradient(self.shapes(), *p)[0]

    def beta_and_gradient(self, *p):
        """beta and grad beta at the point p, scalar-generic."""
        return product_and_gradient(self.shapes(), *p)

    def quadrics(self) -> "QuadricStack | None":
        """The shapes' betas as one QuadricStack (None if some beta is not a quadric), built once."""
        if "_quadrics" not in self.__dict__:
            object.__setattr__(self, "_quadrics", QuadricStack.of(self.shapes()))
        return self.__dict__["_quadrics"]


def _is_numeric(v) -> bool:
    return isinstance(v, (float, int, np.floating, np.ndarray))


def phi_from_f0(f0, beta, k, k0_weight=K0_WEIGHT):
    """phi = f0 / (f0^k + beta)^(1/k), from the measured f0 and the map's beta (k = 0: phi_0 with weight
    ``k0_weight``); the plain formula (for AutoDiffXd and Expression; floats go through
    ``phi_and_gradient``'s log domain)."""
    return _outside_free_space(beta, _plain(f0, (), _free(beta), (), k, k0_weight)[0], 1.0)


def _free(beta):
    """beta, clipped at 0 for Expression: outside the free space f0^k + max(beta, 0) = f0^k > 0, so phi reads
    its boundary value f0 / (f0^k)^(1/k) = 1 and the gradient stays finite, where the plain formula would take
    a negative base to a fractional power (NaN)."""
    return dmath.max(beta, 0.0) if isinstance(beta, Expression) else beta


def _outside_free_space(beta, value, boundary_value):
    """``value`` on the free space (beta > 0), ``boundary_value`` outside it, as the log domain does for
    floats (for AutoDiffXd a branch on the value; Expression keeps the formula, made finite by ``_free``)."""
    if isinstance(beta, Expression):
        return value  # the formula is given max(beta, 0) instead (see ``_free``): cheaper than a branch
    if isinstance(beta, AutoDiffXd) and not beta.value() > 0.0:
        return AutoDiffXd(boundary_value, np.zeros(beta.derivatives().size))
    return value


def _log_domain(obstacle_map: ObstacleMap, f0, grad_f0, p, with_gradient: bool):
    """phi (and grad phi) in floats without over- or underflow, for any k and any number of obstacles.

    With D = f0^k + beta, log D = logaddexp(k log f0, log beta), log beta = sum_i log beta_i, and
        phi      = exp(log f0 - log D / k)
        grad phi = exp(log beta - (1 + 1/k) log D) grad f0
                   - (1/k) sum_i exp(log f0 + log beta - log beta_i - (1 + 1/k) log D) grad beta_i,
    every exponent finite in the free space, up to its boundary (beta_i -> 0 keeps beta / beta_i finite).
    For k = 0 the same with D = w f0 + beta and the exponent 2. Inside an obstacle of the map (some
    beta_i <= 0) phi is undefined; we return its boundary value 1 and a zero gradient, so that a robot
    cutting into an inflated obstacle reads a saturated measurement, never NaN."""
    k, w = obstacle_map.k, obstacle_map.k0_weight
    shapes = obstacle_map.shapes()
    betas = [np.asarray(sh.beta(*p), dtype=float) for sh in shapes]
    # np.broadcast takes at most 64 arrays: fold the shapes pairwise (any number of obstacles)
    shape = functools.reduce(np.broadcast_shapes, [np.shape(b) for b in betas], np.shape(f0))
    inside = np.zeros(shape, dtype=bool)
    for b in betas:
        inside |= b <= 0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore", under="ignore"):
        logs = [np.log(np.where(b > 0, b, 1.0)) for b in betas]
        log_beta = sum(logs)
        f0a = np.asarray(f0, dtype=float)
        log_f0 = np.log(f0a)  # -inf at the source
        phi, log_d, power, c1, c2 = _log_terms(k, w, log_f0, log_beta)
        phi = np.where(inside, 1.0, np.minimum(phi, 1.0))  # phi <= 1 exactly (rounding can give 1 + 1e-16)
        if not with_gradient:
            return phi, None
        a = c1 * np.exp(log_beta - power * log_d)
        g = [a * gi for gi in grad_f0]
        for sh, lb in zip(shapes, logs):
            bg = sh.grad_beta(*p)
            w = c2 * np.exp(log_f0 + log_beta - lb - power * log_d)
            g = [gi - w * bi for gi, bi in zip(g, bg)]
        g = [np.where(inside, 0.0, gi) for gi in g]
    if np.ndim(phi) == 0:
        return float(phi), tuple(float(gi) for gi in g)
    return phi, tuple(g)


def _log_terms(k, w, log_f0, log_beta, m=np):
    """(phi, log D, the power of D and the factors c1, c2 of the gradient's two terms) of ``_log_domain``:
    D = f0^k + beta, or w f0 + beta for k = 0 (m: the maths, numpy, whose warnings the caller holds, or
    ``scalar.FLOATS`` for one point)."""
    if k == 0:
        log_d = m.logaddexp(m.log(w) + log_f0, log_beta)
        return m.exp(m.log(w) + log_f0 - log_d), log_d, 2.0, w, w
    log_d = m.logaddexp(k * log_f0, log_beta)
    return m.exp(log_f0 - log_d / k), log_d, 1.0 + 1.0 / k, 1.0, 1.0 / k


def _log_domain_scalar(obstacle_map: ObstacleMap, f0, grad_f0, p, with_gradient: bool):
    """``_log_domain`` for one point, in plain floats (the modular path's per-step call)."""
    k, w = obstacle_map.k, obstacle_map.k0_weight
    p, f0 = tuple(float(c) for c in p), float(f0)
    shapes = obstacle_map.shapes()
    betas = [float(sh.beta(*p)) for sh in shapes]
    if min(betas) <= 0.0:
        return 1.0, (0.0,) * len(p)
    logs = [math.log(b) for b in betas]
    log_beta = math.fsum(logs)
    log_f0 = math.log(f0) if f0 > 0.0 else -math.inf
    phi, log_d, power, c1, c2 = _log_terms(k, w, log_f0, log_beta, FLOATS)
    phi = min(phi, 1.0)
    if not with_gradient:
        return phi, None
    a = c1 * math.exp(log_beta - power * log_d)
    g = [a * float(gi) for gi in grad_f0]
    if log_f0 > -math.inf:
        for sh, lb in zip(shapes, logs):
            bg = sh.grad_beta(*p)
            w = c2 * math.exp(log_f0 + log_beta - lb - power * log_d)
            for i, bi in enumerate(bg):
                g[i] -= w * float(bi)
    return phi, tuple(g)


def _check(obstacle_map: ObstacleMap, p) -> None:
    if len(p) != obstacle_map.dimension:
        raise ValueError(f"a point of {len(p)} coordinates for a map in R^{obstacle_map.dimension} "
                         "(give the time as t=...)")


def _scalars(f0, p) -> bool:
    return np.ndim(f0) == 0 and all(np.ndim(c) == 0 for c in p)


def phi_value(obstacle_map: ObstacleMap, f0, *p):
    """phi at the point p given the measured f0 there: the log domain for floats, the formula otherwise."""
    _check(obstacle_map, p)
    if _is_numeric(f0) and _is_numeric(p[0]):
        if _scalars(f0, p):
            return _log_domain_scalar(obstacle_map, f0, None, p, with_gradient=False)[0]
        return _log_domain(obstacle_map, f0, None, p, with_gradient=False)[0]
    return phi_from_f0(f0, obstacle_map.beta(*p), obstacle_map.k, obstacle_map.k0_weight)


def phi_gap(obstacle_map: ObstacleMap, f0, *p):
    """1 - phi at the point p (floats or numpy arrays), without cancellation: 1 - phi = -expm1(-softplus(L) / k)
    with L = log beta - k log f0. Positive on the free space even where phi itself rounds to 1
    (1 - phi < 1.1e-16, e.g. far from the source for large k), 0 on the boundary and inside obstacles."""
    k = obstacle_map.k
    _check(obstacle_map, p)
    shape = np.broadcast_shapes(np.shape(f0), *(np.shape(c) for c in p))
    p = tuple(np.broadcast_to(np.asarray(c, dtype=float), shape) for c in p)
    f0 = np.broadcast_to(np.asarray(f0, dtype=float), shape)
    betas = np.array([np.broadcast_to(np.asarray(sh.beta(*p), dtype=float), shape) for sh in obstacle_map.shapes()])
    blocked = (betas <= 0.0).any(axis=0)
    with np.errstate(all="ignore"):
        # log phi = -softplus(L) / k with L = log beta - k log f0 (phi = (1 + beta / f0^k)^(-1/k)),
        # or -softplus(log beta - log(w f0)) for k = 0: no difference of two large logs
        log_beta = np.log(np.where(betas > 0.0, betas, 1.0)).sum(axis=0)
        L = log_beta - (np.log(obstacle_map.k0_weight * f0) if k == 0 else k * np.log(f0))
        gap = -np.expm1(-np.logaddexp(0.0, L) / (1.0 if k == 0 else k))
    gap = np.where(blocked, 0.0, np.where(f0 <= 0.0, 1.0, gap))
    return float(gap) if gap.ndim == 0 else gap


def phi_and_gradient(obstacle_map: ObstacleMap, f0, grad_f0, *p):
    """phi and its closed-form gradient (n components) at the point p, given f0 and grad f0 there."""
    _check(obstacle_map, p)
    if _is_numeric(f0) and _is_numeric(p[0]):
        if _scalars(f0, p) and np.ndim(grad_f0[0]) == 0:
            return _log_domain_scalar(obstacle_map, f0, grad_f0, p, with_gradient=True)
        return _log_domain(obstacle_map, f0, grad_f0, p, with_gradient=True)
    k, w = obstacle_map.k, obstacle_map.k0_weight
    beta, grad_beta = obstacle_map.beta_and_gradient(*p)
    phi, *g = _plain(f0, grad_f0, _free(beta), grad_beta, k, w)
    return _outside_free_space(beta, phi, 1.0), tuple(_outside_free_space(beta, gi, 0.0) for gi in g)


def _plain(f0, grad_f0, beta, grad_beta, k, w):
    """(phi, g_1, ..., g_n) by the plain formulas, beta made finite by ``_free`` (no gradient for empty
    ``grad_f0``, ``grad_beta``); for k an Expression (a parameter of a compiled map) both forms, chosen by
    its value."""
    if isinstance(k, Expression):
        zero, positive = _phi_and_gradient_k0(f0, grad_f0, beta, grad_beta, w), _phi_and_gradient_k(f0, grad_f0,
                                                                                                    beta, grad_beta, k)
        return tuple(if_then_else(k > 0.0, a, b) for a, b in zip(positive, zero))
    if k == 0:
        return _phi_and_gradient_k0(f0, grad_f0, beta, grad_beta, w)
    return _phi_and_gradient_k(f0, grad_f0, beta, grad_beta, k)


def _phi_and_gradient_k0(f0, grad_f0, beta, grad_beta, w):
    """phi_0 = w f0 / (w f0 + beta) and its gradient (the plain formula): (phi, g_1, ..., g_n)."""
    d = w * f0 + beta
    scale = w / (d * d)
    return (w * f0 / d,) + tuple(scale * (beta * gf - f0 * gb) for gf, gb in zip(grad_f0, grad_beta))


def _phi_and_gradient_k(f0, grad_f0, beta, grad_beta, k):
    """phi = f0 / (f0^k + beta)^(1/k) and its gradient (the plain formula): (phi, g_1, ..., g_n)."""
    d = f0**k + beta
    scale = d ** (-1.0 - 1.0 / k)
    return (f0 * d ** (-1.0 / k),) + tuple(scale * (beta * gf - f0 * gb / k) for gf, gb in zip(grad_f0, grad_beta))


FIELD_CHUNK = 1_000_000  # our choice: (points x shapes) values held at once by ``phi_field`` (a few tens of MB)


def _stacked(obstacle_map: ObstacleMap, stack: QuadricStack, f0, grad_f0, x, y, with_gradient: bool):
    """``_log_domain`` for 1-D points, every shape at once (P x n arrays)."""
    k, w = obstacle_map.k, obstacle_map.k0_weight
    beta, grads = stack.beta_and_gradient(x, y, with_gradient)
    inside = np.any(beta <= 0, axis=1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore", under="ignore"):
        logs = np.log(np.where(beta > 0, beta, 1.0))
        log_beta = logs.sum(axis=1)
        log_f0 = np.log(f0)  # -inf at the source
        phi, log_d, power, c1, c2 = _log_terms(k, w, log_f0, log_beta)
        phi = np.where(inside, 1.0, np.minimum(phi, 1.0))
        if not with_gradient:
            return phi, None
        a = c1 * np.exp(log_beta - power * log_d)
        weights = c2 * np.exp((log_f0 + log_beta - power * log_d)[:, None] - logs)
        g = [a * gf - np.sum(weights * gb, axis=1) for gf, gb in zip(grad_f0, grads)]
    return phi, tuple(np.where(inside, 0.0, gi) for gi in g)


def phi_field(obstacle_map: ObstacleMap, field, *p, t=0.0, with_gradient: bool = True):
    """phi (and grad phi) at many points for a source field, as ``phi_at`` and ``grad_phi_at`` give them,
    with every shape of a planar map at once (its betas as one QuadricStack) in chunks of FIELD_CHUNK
    values: the work is numpy's, whatever the number of obstacles. Returns (phi, gradient components or
    None), shaped as the coordinates."""
    _check(obstacle_map, p)
    p = np.broadcast_arrays(*[np.asarray(c, dtype=float) for c in p])
    stack = obstacle_map.quadrics() if len(p) == 2 else None
    if stack is None:  # a shape whose beta is not a planar quadric: the shapes one by one
        f0 = field.f0(*p, t=t)
        if not with_gradient:
            return phi_value(obstacle_map, f0, *p), None
        return phi_and_gradient(obstacle_map, f0, field.grad_f0(*p, t=t), *p)
    x, y = p
    xs, ys = x.ravel(), y.ravel()
    phi, gx, gy = np.empty(xs.size), np.empty(xs.size), np.empty(xs.size)
    step = max(1, FIELD_CHUNK // len(stack.offset))
    for lo in range(0, xs.size, step):
        cx, cy = xs[lo:lo + step], ys[lo:lo + step]
        f0, g0 = field.f0(cx, cy, t=t), field.grad_f0(cx, cy, t=t)
        values, g = _stacked(obstacle_map, stack, f0, g0, cx, cy, with_gradient)
        phi[lo:lo + step] = values
        if g is not None:
            gx[lo:lo + step], gy[lo:lo + step] = g
    grad = (gx.reshape(x.shape), gy.reshape(x.shape)) if with_gradient else None
    return phi.reshape(x.shape), grad


def phi_at(obstacle_map: ObstacleMap, field, *p, t=0.0):
    """phi at the point p for a source field (float or numpy arrays): the value the agent would compute there."""
    return phi_value(obstacle_map, field.f0(*p, t=t), *p)


def grad_phi_at(obstacle_map: ObstacleMap, field, *p, t=0.0):
    """grad phi at the point p for a source field: the true gradient that the ESC loop never measures."""
    return phi_and_gradient(obstacle_map, field.f0(*p, t=t), field.grad_f0(*p, t=t), *p)[1]
