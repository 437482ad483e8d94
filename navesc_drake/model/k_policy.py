"""How the order k of the navigation function changes when the map grows: one type per policy, each a
YAML variant of ``navigation.k_policy`` (``!Fixed {}``, ``!Increment {}``, ``!Adaptive {k_max: 30,
k_above_obstacles: true, barrier_gap: 1e-11}``) with one method, ``next_k(new_map, field, t)``.

* ``Fixed``: k stays.
* ``Increment``: the paper's rule, k + 1 at every discovery (from k = 0 in an unknown world).
* ``Adaptive``: the smallest k, not below the current one, for which phi on the current map has no local
  minimum other than the source, short of a k that loses the barrier to rounding (see below: that may
  lower k). A Rimon-Koditschek function is a navigation function for k large enough, but "large enough"
  depends on the map; the paper's +1 rule can fall short (in the bundled omni world,
  k = 3 after three discoveries leaves a spurious minimum that k = 4 removes). Its check uses the true
  source potential, which the agent itself would not have.

  No spurious minimum is not enough: a small k leaves a plateau. Along a ray from the source, beyond the
  obstacles (distance d large against their spacing), f0 ~ d^2 and each of the n obstacles' beta_i ~ d^2,
  so phi ~ d^2 / (d^(2k) + c d^(2n))^(1/k): for k <= n the obstacles' beta outgrows f0^k and phi stops
  rising with distance (flat for k = n, falling for k < n), and the ESC, whose speed follows |grad phi|,
  crawls over a region with no minimum in it. ``Adaptive`` therefore also asks for k >= n + 1
  (``k_above_obstacles``), which makes f0^k outgrow beta. Measured on 100 random unknown worlds with the
  non-stalling loop: k fixed at 1, 2, 3, 4 reaches on 67, 93, 99, 100 of them; the adaptive check alone
  (k = 1 on most maps) on 75; with k >= n + 1 on 100, by proximity and by lidar. The paper's fixed k = 6 for
  its five known obstacles is n + 1; its +1 rule from k = 0 gives k = n, the flat case.

  A field that is not a navigation function's f0 (a shadowed RSSI) has minima of its own, which no k
  removes; ``Adaptive`` does not count them (``field_minima``), nor the goal where f0 = 0 off the source
  (a plume's peak). Raising k for them flattened phi: at k = 30 with f0 > 1, phi is 1 to rounding on both
  sides of an obstacle's boundary, and the barrier is lost.

  Nor does ``Adaptive`` keep a k at which the barrier is lost to rounding. Near an obstacle's boundary
  1 - phi ~ beta / (k f0^k): where f0 > 1 there (an f0 scaled up, as the 3-sigma margin of a shadowed RSSI
  scales it by about 16) it falls geometrically with k, and the loop reads 1 - phi only to its resolution
  (the log barrier adds delta = 1e-12 to it; phi itself is a float near 1). On one shadowed world k = 8
  left 1 - phi = 9e-16 at 3 mm from a disc (3e-11 at k = 5), and the agent drove into it. So k is at most
  the largest value at which 1 - phi, 1e-3 workspace radii outside every known obstacle, is at least
  ``barrier_gap`` (1e-11, ten times delta; ``barrier_resolved``), lower than the current k if a discovery
  has taken the barrier from it: a spurious minimum may then remain, and the agent may stall at it, but it
  keeps its barrier by the obstacles (the workspace's wall is not checked: there the pull to the source and
  the wall's push both point inwards). Quadratic f0 keep 1 - phi far above the level there at the k they
  need (1e-6 to 0.78 on the bundled maps). A gap below it is no collision by itself: particle_plume's
  fixed k = 6 leaves 4e-18 by an obstacle upwind of the source, where the inverted plume is f0 = 730, and
  its agent, which starts downwind, never goes there.
"""


import dataclasses

import numpy as np

from .log_barrier import DELTA
from .navigation import ObstacleMap, grad_phi_at, phi_at, phi_gap
from .shapes import norms, offset_points

__all__ = ["Adaptive", "BARRIER_DISTANCE", "BARRIER_GAP", "FIELD_MINIMUM_RADIUS", "Fixed", "GOAL_PHI", "GRID",
           "Increment", "KPolicy", "adaptive_k", "barrier_gap", "barrier_resolved", "field_minima", "local_minima"]


def _free(obstacle_map: ObstacleMap, p, margin: float = 0.0):
    ok = obstacle_map.workspace.beta(*p.T) > 0
    for o in obstacle_map.obstacles:
        ok &= o.beta(*p.T) > margin
    return ok


GOAL_PHI = 1e-12  # our choice: phi at or below this is the goal's (phi = 0 only where f0 = 0; a spurious
# minimum has phi of order 0.01 to 1, the descent ends within 1e-9 m of f0's zero, where phi ~ 1e-18)
FIELD_MINIMUM_RADIUS = 0.1  # our choice: a minimum of phi within 0.1 workspace radii of one of phi without the
# obstacles is the field's (the obstacles move a field's minimum by less than their size)
GRID = {2: 30, 3: 16}  # our choice: starts per axis of the search, about 700 in the disc and 2,100 in the ball
BARRIER_GAP = 10.0 * DELTA  # our choice: the least 1 - phi by an obstacle that the loop still reads (ten
# times the log barrier's delta), Adaptive.barrier_gap's default
BARRIER_DISTANCE = 1e-3  # our choice: where that gap is read, in workspace radii outside each known obstacle
BARRIER_RAYS = {2: 64, 3: 256}  # our choice: rays per obstacle at which it is read (and 2n along its axes)


def _descend(obstacle_map: ObstacleMap, field, p: np.ndarray, t: float, step0: float,
             iterations: int = 4000) -> np.ndarray:
    """Each row of ``p`` moved down phi by a descent with an adaptive step (from ``step0``), kept in free space."""
    step = np.full(len(p), step0)
    with np.errstate(all="ignore"):
        val = phi_at(obstacle_map, field, *p.T, t=t)
        for _ in range(iterations):
            active = step > 1e-10
            if not active.any():
                break
            G = np.column_stack(grad_phi_at(obstacle_map, field, *p.T, t=t))
            size = norms(G)
            size = np.where(size > 0, size, 1.0)
            cand = p - (step / size)[:, None] * G
            cv = phi_at(obstacle_map, field, *cand.T, t=t)
            better = active & _free(obstacle_map, cand) & (cv < val)
            p = np.where(better[:, None], cand, p)
            val = np.where(better, cv, val)
            step = np.where(better, step * 1.5, step * 0.5)
    return p


def local_minima(obstacle_map: ObstacleMap, field, t: float = 0.0, grid: int | None = None,
                 iterations: int = 4000, source_tolerance: float = 1e-3) -> list[tuple]:
    """Local minima of phi on the free space of ``obstacle_map`` other than the source: a descent with an
    adaptive step from every start of a grid over the workspace (``grid`` per axis, ``GRID`` by the
    dimension), each end kept where phi's Hessian is positive definite and its gradient vanishes.

    A minimum where phi = 0 (f0 = 0: where the agent's transform puts the source) is the goal, not a
    spurious one, wherever it lies: a plume's peak lies a little downwind of its source, and a transform
    with a margin or a wrong estimate can be 0 on a whole disc about it."""
    ws = obstacle_map.workspace
    n = len(ws.center)
    grid = GRID.get(n, 16) if grid is None else grid
    g = np.linspace(-1.0, 1.0, grid) * ws.radius * 0.98
    axes = np.meshgrid(*(ws.center[i] + g for i in range(n)))
    p = np.column_stack([a.ravel() for a in axes])
    p = _descend(obstacle_map, field, p[_free(obstacle_map, p, margin=1e-3)], t, 0.05 * ws.radius, iterations)
    source = np.array(field.source_position(t), dtype=float)
    with np.errstate(all="ignore"):
        at_goal = phi_at(obstacle_map, field, *p.T, t=t) <= GOAL_PHI
    ends = p[(norms(p - source) > source_tolerance) & ~at_goal]
    found: list[np.ndarray] = []
    for q in ends:
        if any(norms((q - f)[None])[0] < 1e-2 for f in found):
            continue
        if _is_minimum(obstacle_map, field, q, t):
            found.append(q)
    return [tuple(map(float, f)) for f in found]


def field_minima(obstacle_map: ObstacleMap, field, points, t: float = 0.0) -> np.ndarray:
    """For each minimum of phi in ``points``, whether it is the field's own: phi with the obstacles taken away
    (the workspace and k kept) has a local minimum within ``FIELD_MINIMUM_RADIUS`` workspace radii of it. Such
    a minimum (shadowing's, a wrong estimate's) is f0's: no k removes it, and raising k for it only flattens
    phi."""
    points = np.atleast_2d(np.asarray(points, dtype=float))
    if not points.size:
        return np.zeros(0, dtype=bool)
    bare = dataclasses.replace(obstacle_map, obstacles=())
    ends = _descend(bare, field, points.copy(), t, 0.01 * obstacle_map.workspace.radius)
    with np.errstate(all="ignore"):
        at_goal = phi_at(bare, field, *ends.T, t=t) <= GOAL_PHI
    near = norms(ends - points) <= FIELD_MINIMUM_RADIUS * obstacle_map.workspace.radius
    return np.array([bool(n and not g and _is_minimum(bare, field, e, t)) for n, g, e in zip(near, at_goal, ends)])


def _is_minimum(obstacle_map, field, q, t, d: float = 1e-6) -> bool:
    n = len(q)
    H = np.zeros((n, n))
    for j, e in enumerate(np.eye(n)):
        gp = np.array(grad_phi_at(obstacle_map, field, *(q + d * e), t=t))
        gm = np.array(grad_phi_at(obstacle_map, field, *(q - d * e), t=t))
        H[:, j] = (gp - gm) / (2 * d)
    H = 0.5 * (H + H.T)
    grad = np.array(grad_phi_at(obstacle_map, field, *q, t=t), dtype=float)
    scale = np.abs(H).max()
    return bool(scale > 0 and np.all(np.linalg.eigvalsh(H) > 1e-9 * scale)
                and norms(grad[None])[0] < 1e-6 * max(scale, 1e-300) ** 0.5 + 1e-9)


def barrier_gap(obstacle_map: ObstacleMap, field, t: float = 0.0) -> float:
    """The least 1 - phi at ``BARRIER_DISTANCE`` workspace radii outside each known obstacle
    (``BARRIER_RAYS`` points on each, those in free space), in the log domain (``phi_gap``): how much of
    the barrier the loop has to read next to an obstacle. 1 with no obstacle."""
    ws = obstacle_map.workspace
    n = len(ws.center)
    gaps = [1.0]
    for o in obstacle_map.obstacles:
        q = offset_points(o, BARRIER_DISTANCE * ws.radius, BARRIER_RAYS[n])
        q = q[_free(obstacle_map, q)]
        if len(q):
            with np.errstate(all="ignore"):
                gaps.append(float(np.min(phi_gap(obstacle_map, field.f0(*q.T, t=t), *q.T))))
    return min(gaps)


def barrier_resolved(obstacle_map: ObstacleMap, field, t: float = 0.0, least: float = BARRIER_GAP) -> bool:
    """Whether ``barrier_gap`` is at least ``least`` (always, for ``least`` = 0)."""
    return least <= 0.0 or barrier_gap(obstacle_map, field, t) >= least


def adaptive_k(obstacle_map: ObstacleMap, field, k_min: float, k_max: int = 30, t: float = 0.0,
               k_above_obstacles: bool = True, least_gap: float = BARRIER_GAP) -> float:
    """The smallest integer k >= max(k_min, 1) whose phi has no spurious local minimum on this map but the
    field's own (``field_minima``: no k removes those) and, with ``k_above_obstacles``, k >= n + 1 for the
    n obstacles of the map (at most k_max); but never one whose barrier is below ``least_gap``
    (``barrier_resolved``). Then the largest k below the first such one that keeps the barrier: k_min (the
    current k) itself if it does, a lower k if the new map has taken the barrier from the current one, and
    k_min if no k >= 1 keeps it."""
    k_now = k_min
    if k_above_obstacles:
        k_min = max(k_min, min(len(obstacle_map.obstacles) + 1, k_max))
    k = max(int(np.ceil(k_min)), 1)
    while k <= k_max:
        at_k = dataclasses.replace(obstacle_map, k=float(k))
        if not barrier_resolved(at_k, field, t, least_gap):
            lower = sorted({float(j) for j in range(1, k)} | ({float(k_now)} if 0 < k_now < k else set()),
                           reverse=True)
            for j in lower:
                if barrier_resolved(dataclasses.replace(obstacle_map, k=j), field, t, least_gap):
                    return j
            return float(k_now)
        if field_minima(at_k, field, local_minima(at_k, field, t), t).all():
            return float(k)
        k += 1
    return float(max(k_max, k_min))  # none up to k_max: the largest allowed, never below the current k


@dataclasses.dataclass
class Fixed:
    """k stays what the scenario sets. Every policy has ``next_k(new_map, field, t)``: k after a map
    update (``new_map`` is the new map, still with the old k)."""

    name = "fixed"

    def next_k(self, obstacle_map: ObstacleMap, field, t: float = 0.0) -> float:
        return obstacle_map.k


@dataclasses.dataclass
class Increment:
    """The paper's rule: k + 1 at every discovery."""

    name = "increment"

    def next_k(self, obstacle_map: ObstacleMap, field, t: float = 0.0) -> float:
        """k + 1."""
        return obstacle_map.k + 1.0


@dataclasses.dataclass
class Adaptive:
    """The smallest k >= the current one whose phi has no spurious local minimum (the goal where phi = 0 and
    the field's own minima do not count: ``adaptive_k``) and, with ``k_above_obstacles``, k >= n + 1 for the
    n obstacles of the map (at most ``k_max``), short of where 1 - phi next to an obstacle falls below
    ``barrier_gap``, and below the current k where the new map has taken the barrier from it."""

    name = "adaptive"
    k_max: int = 30
    k_above_obstacles: bool = True
    barrier_gap: float = BARRIER_GAP  # our choice (see BARRIER_GAP); 0 lets k rise past the barrier's loss

    def next_k(self, obstacle_map: ObstacleMap, field, t: float = 0.0) -> float:
        """The smallest k >= the current one with no spurious minimum (and k >= n + 1), at most k_max and
        no higher than keeps the barrier readable (``barrier_gap``), lower if the current k does not."""
        return adaptive_k(obstacle_map, field, obstacle_map.k, self.k_max, t, self.k_above_obstacles,
                          self.barrier_gap)


KPolicy = Fixed | Increment | Adaptive
