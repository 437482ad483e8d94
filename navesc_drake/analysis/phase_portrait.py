"""The averaged ESC's phase portrait: its vector field on a grid and its equilibria.

The averaged field p' = K [I + (h/omega) J] grad phi(p) vanishes exactly where grad phi does (the matrix
is invertible: its determinant is K^2 (1 + h^2 / omega^2) > 0), so its equilibria are the critical points
of phi: the source (a minimum), and for a navigation function one saddle per obstacle (Morse theory:
minima - saddles + maxima = 1 - number of obstacles on the disc with holes, with no maxima in the
interior). They are found here by Newton's method on grad phi = 0 from a grid of starts, with the Hessian
by central differences of the closed-form gradient, and classified by its eigenvalues.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..model.averaging import averaged_matrix
from ..model.navigation import grad_phi_at
from .linearization import _central_jacobian, _grad_phi

__all__ = ["CriticalPoint", "averaged_field", "critical_points"]


@dataclasses.dataclass(frozen=True)
class CriticalPoint:
    """A zero of grad phi: ``kind`` is "minimum", "saddle" or "maximum" (Hessian eigenvalue signs)."""

    point: tuple[float, float]
    kind: str
    hessian_eigenvalues: tuple[float, float]


def averaged_field(scenario, obstacle_map=None, n: int = 60, t: float = 0.0):
    """(X, Y, U, V): the averaged field K [I + (h/omega) J] grad phi on an n x n grid over the workspace,
    NaN outside the free space of ``obstacle_map`` (default: the scenario's initial map)."""
    m = scenario.make_obstacle_map() if obstacle_map is None else obstacle_map
    e = scenario.esc
    ws = m.workspace
    g = np.linspace(-ws.radius, ws.radius, n)
    X, Y = np.meshgrid(ws.center[0] + g, ws.center[1] + g)
    free = np.asarray(m.beta(X, Y) > 0)
    for o in m.obstacles:
        free &= o.beta(X, Y) > 0
    with np.errstate(all="ignore"):
        gx, gy = grad_phi_at(m, scenario.make_source_field(), X, Y, t=t)
    M = averaged_matrix(e.omega, e.alpha, e.C, e.h, e.demodulation_phase)
    U = np.where(free, M[0, 0] * gx + M[0, 1] * gy, np.nan)
    V = np.where(free, M[1, 0] * gx + M[1, 1] * gy, np.nan)
    return X, Y, U, V


def _hessian(m, field, p, t, d: float = 1e-6) -> np.ndarray:
    H = _central_jacobian(_grad_phi(m, field, t), p, d)
    return 0.5 * (H + H.T)


def _newton(m, field, p, t, iterations: int = 60):
    """Newton on grad phi = 0 with a step capped at 0.05 R; None if it leaves the free space or stalls."""
    cap = 0.05 * m.workspace.radius
    for _ in range(iterations):
        g = np.array(grad_phi_at(m, field, *p, t=t))
        H = _hessian(m, field, p, t)
        try:
            step = np.linalg.solve(H, g)
        except np.linalg.LinAlgError:
            return None
        norm = np.hypot(*step)
        p = p - (step if norm <= cap else step * cap / norm)
        if not m.beta(*p) > 0 or any(not o.beta(*p) > 0 for o in m.obstacles):
            return None
        if norm < 1e-12:
            return p
    g = np.array(grad_phi_at(m, field, *p, t=t))
    return p if np.hypot(*g) < 1e-9 * max(1.0, np.abs(_hessian(m, field, p, t)).max()) else None


def critical_points(scenario, obstacle_map=None, grid: int = 24, t: float = 0.0) -> list[CriticalPoint]:
    """The critical points of phi on the free space (the averaged field's equilibria), each found once.

    Args:
        scenario: the Scenario (its source field; its initial map unless ``obstacle_map`` is given).
        obstacle_map: the map to analyse.
        grid: starts per side of the grid over the workspace.
        t: the source's time.
    Returns:
        The CriticalPoints, the minima first.
    """
    m = scenario.make_obstacle_map() if obstacle_map is None else obstacle_map
    field = scenario.make_source_field()
    ws = m.workspace
    g = np.linspace(-0.97, 0.97, grid) * ws.radius
    found: list[CriticalPoint] = []
    for x in ws.center[0] + g:
        for y in ws.center[1] + g:
            p0 = np.array([x, y])
            if not m.beta(*p0) > 0 or any(not o.beta(*p0) > 0 for o in m.obstacles):
                continue
            p = _newton(m, field, p0, t)
            if p is None or any(np.hypot(*(p - np.array(c.point))) < 1e-6 * ws.radius for c in found):
                continue
            lam = np.linalg.eigvalsh(_hessian(m, field, p, t))
            kind = "minimum" if lam.min() > 0 else ("maximum" if lam.max() < 0 else "saddle")
            found.append(CriticalPoint((float(p[0]), float(p[1])), kind, (float(lam[0]), float(lam[1]))))
    return sorted(found, key=lambda c: (c.kind != "minimum", c.kind, c.point))
