"""The true gradient flow of phi, p' = -grad phi(p): the path the paper draws in magenta.

Only the path matters for the figure, so it is integrated in arc length, dp/ds = -grad phi / |grad phi|,
with classical RK4, which keeps the step uniform in space where |grad phi| is tiny (far from the source) or
large (near obstacles).

The work is bounded whatever the world: at most ``MAX_FLOW_STEPS`` steps, the step scaled with the workspace
(``STEP_PER_RADIUS``: the same resolution in the figure for any size), and the path ends at the source, at a
point where the gradient vanishes (a critical point, or the inside of an obstacle) or when its length runs
out, or when it circles in place (it found a minimum other than the source). With many obstacles grad phi
is evaluated for all of them at once (``phi_field``).
"""

from __future__ import annotations

import numpy as np

from ..model.navigation import ObstacleMap, grad_phi_at, phi_field
from ..model.source_field import SourceField

__all__ = ["MAX_FLOW_STEPS", "STEP_PER_RADIUS", "gradient_flow_path"]

STEP_PER_RADIUS = 0.002 / 3.0  # our choice: 0.002 m a step in the 3 m workspace, finer than a pixel
MAX_FLOW_STEPS = 12_000  # our choice: 8 workspace radii at that step, the longest path drawn
FEW_SHAPES = 32  # our choice: up to this many shapes, the shape-by-shape float path is the faster one
STALL_STEPS = 200  # our choice: a path that moves less than STALL_STEPS / 10 steps' length over STALL_STEPS
# steps circles a minimum (a spurious one, or a saddle's neighbourhood): it ends there


def gradient_flow_path(
    obstacle_map: ObstacleMap,
    field: SourceField,
    start,
    t: float = 0.0,
    step: float | None = None,
    tolerance: float = 0.005,
    max_length: float | None = None,
    max_steps: int = MAX_FLOW_STEPS,
) -> np.ndarray:
    """Points (N x 2) of the gradient-flow path from ``start`` until within ``tolerance`` of the source (at
    least 2.5 steps), at a point where grad phi vanishes, where it circles in place, or after ``max_length``
    (8 workspace radii) or ``max_steps`` steps. The step defaults to STEP_PER_RADIUS of the workspace radius,
    longer if ``max_length`` would take more than ``max_steps``."""
    goal = np.array(field.source_position(t), dtype=float)
    radius = obstacle_map.workspace.radius
    if max_length is None:
        max_length = 8.0 * radius
    if step is None:  # lengthened so that max_length takes at most max_steps
        step = max(STEP_PER_RADIUS * radius, max_length / max_steps)
    tolerance = max(tolerance, 2.5 * step)  # a path of fixed steps cannot settle closer than a step (2.5: our choice)
    few = len(obstacle_map.shapes()) <= FEW_SHAPES or obstacle_map.quadrics() is None

    def direction(p):
        if few:
            g = np.array(grad_phi_at(obstacle_map, field, p[0], p[1], t=t), dtype=float)
        else:
            _, (gx, gy) = phi_field(obstacle_map, field, p[0], p[1], t=t)
            g = np.array([float(gx), float(gy)])
        n = np.hypot(g[0], g[1])
        return -g / n if n > 0 else np.zeros(2)

    p = np.array(start, dtype=float)
    path = [p.copy()]
    for _ in range(min(int(max_length / step), max_steps)):
        if np.hypot(*(p - goal)) < tolerance:
            break
        k1 = direction(p)
        if not k1.any():  # a critical point or the inside of an obstacle: the flow stops here
            break
        k2 = direction(p + 0.5 * step * k1)
        k3 = direction(p + 0.5 * step * k2)
        k4 = direction(p + step * k3)
        p = p + step / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        path.append(p.copy())
        if len(path) > STALL_STEPS and np.hypot(*(p - path[-1 - STALL_STEPS])) < 0.1 * STALL_STEPS * step:
            break
    return np.array(path)
