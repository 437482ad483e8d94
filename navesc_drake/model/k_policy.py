"""How the order k of the navigation function changes when the map grows: one type per policy, each a
YAML variant of ``navigation.k_policy`` (``!Fixed {}``, ``!Increment {}``,
``!Adaptive {k_max: 30, k_above_obstacles: true}``) with one method, ``next_k(new_map, field, t)``.

* ``Fixed``: k stays.
* ``Increment``: the paper's rule, k + 1 at every discovery (from k = 0 in an unknown world).
* ``Adaptive``: the smallest k, not below the current one, for which phi on the current map has no local
  minimum other than the source. A Rimon-Koditschek function is a navigation function for k large enough,
  but "large enough" depends on the map; the paper's +1 rule can fall short (in the bundled omni world,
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
"""


import dataclasses

import numpy as np

from .navigation import ObstacleMap, grad_phi_at, phi_at

__all__ = ["Adaptive", "FIELD_MINIMUM_RADIUS", "Fixed", "GOAL_PHI", "GRID", "Increment", "KPolicy", "adaptive_k",
           "field_minima", "local_minima"]


def _free(obstacle_map: ObstacleMap, p, margin: float = 0.0):
    ok = obstacle_map.workspace.beta(*p.T) > 0
    for o in obstacle_map.obstacles:
        ok &= o.beta(*p.T) > margin
    return ok


def _norms(v) -> np.ndarray:
    """|v| of each row of ``v`` (N, n)."""
    return np.hypot(v[:, 0], v[:, 1]) if v.shape[1] == 2 else np.sqrt((v * v).sum(axis=1))


GOAL_PHI = 1e-12  # our choice: phi at or below this is the goal's (phi = 0 only where f0 = 0; a spurious
# minimum has phi of order 0.01 to 1, the descent ends within 1e-9 m of f0's zero, where phi ~ 1e-18)
FIELD_MINIMUM_RADIUS = 0.1  # our choice: a minimum of phi within 0.1 workspace radii of one of phi without the
# obstacles is the field's (the obstacles move a field's minimum by less than their size)
GRID = {2: 30, 3: 16}  # our choice: starts per axis of the search, about 700 in the disc and 2,100 in the ball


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
            size = _norms(G)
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
    ends = p[(_norms(p - source) > source_tolerance) & ~at_goal]
    found: list[np.ndarray] = []
    for q in ends:
        if any(_norms((q - f)[None])[0] < 1e-2 for f in found):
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
    near = _norms(ends - points) <= FIELD_MINIMUM_RADIUS * obstacle_map.workspace.radius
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
                and _norms(grad[None])[0] < 1e-6 * max(scale, 1e-300) ** 0.5 + 1e-9)


def adaptive_k(obstacle_map: ObstacleMap, field, k_min: float, k_max: int = 30, t: float = 0.0,
               k_above_obstacles: bool = True) -> float:
    """The smallest integer k >= max(k_min, 1) whose phi has no spurious local minimum on this map but the
    field's own (``field_minima``: no k removes those) and, with ``k_above_obstacles``, k >= n + 1 for the
    n obstacles of the map (at most k_max)."""
    if k_above_obstacles:
        k_min = max(k_min, min(len(obstacle_map.obstacles) + 1, k_max))
    k = max(int(np.ceil(k_min)), 1)
    while k <= k_max:
        at_k = dataclasses.replace(obstacle_map, k=float(k))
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
    n obstacles of the map (at most ``k_max``)."""

    name = "adaptive"
    k_max: int = 30
    k_above_obstacles: bool = True

    def next_k(self, obstacle_map: ObstacleMap, field, t: float = 0.0) -> float:
        """The smallest k >= the current one with no spurious minimum (and k >= n + 1), at most k_max."""
        return adaptive_k(obstacle_map, field, obstacle_map.k, self.k_max, t, self.k_above_obstacles)


KPolicy = Fixed | Increment | Adaptive
