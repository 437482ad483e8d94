"""The true gradient flow of phi, p' = -grad phi(p): the path the paper draws in magenta.

Only the path matters for the figure, so it is integrated in arc length, dp/ds = -grad phi / |grad phi|,
with classical RK4, which keeps the step uniform in space where |grad phi| is tiny (far from the source) or
large (near obstacles).
"""

from __future__ import annotations

import numpy as np

from ..model.navigation import ObstacleMap, grad_phi_at
from ..model.source_field import SourceField

__all__ = ["gradient_flow_path"]


def gradient_flow_path(
    obstacle_map: ObstacleMap,
    field: SourceField,
    start,
    t: float = 0.0,
    step: float = 0.002,
    tolerance: float = 0.005,
    max_length: float | None = None,
) -> np.ndarray:
    """Points (N x 2) of the gradient-flow path from ``start`` until within ``tolerance`` of the source."""
    goal = np.array(field.source_position(t), dtype=float)
    if max_length is None:
        max_length = 8.0 * obstacle_map.workspace.radius

    def direction(p):
        g = np.array(grad_phi_at(obstacle_map, field, p[0], p[1], t), dtype=float)
        n = np.hypot(g[0], g[1])
        return -g / n if n > 0 else np.zeros(2)

    p = np.array(start, dtype=float)
    path = [p.copy()]
    for _ in range(int(max_length / step)):
        if np.hypot(*(p - goal)) < tolerance:
            break
        k1 = direction(p)
        k2 = direction(p + 0.5 * step * k1)
        k3 = direction(p + 0.5 * step * k2)
        k4 = direction(p + step * k3)
        p = p + step / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        path.append(p.copy())
    return np.array(path)
