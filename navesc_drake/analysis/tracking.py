"""The averaged loop's lag behind a moving source: the tracking error it predicts.

Near the source p_s the averaged loop is linear in e = p_av - p_s (the paper's appendix):

    e' = A e - v_s,    A = M grad^2 phi(p_s),    grad^2 phi(p_s) = beta(p_s)^(-1/k) diag(2 q_x, 2 q_y),

with M = ``model.averaging.averaged_matrix`` (the skew term K (h/omega) J included). For a source moving
at constant speed whose velocity turns at the rate Omega (0 on a straight segment, v / R on a circle of
radius R; positive counter-clockwise), v_s(t) = R(Omega t) V, and where A commutes with rotations
(q_x = q_y: A = a I + b J+) the error settles on e(t) = R(Omega t) E with

    Omega J+ E = A E - V,   so   E = (A - Omega J+)^(-1) V,   J+ = [[0, -1], [1, 0]].

|E| = v / |lambda - i Omega| for the eigenvalue lambda = a + i b of A: on a straight path the lag is
v / |lambda|; turning with the skew (counter-clockwise: b > 0 for C < 0) it is larger, against it
(clockwise) smaller. Along a path, A is taken at p_s(t) and Omega from the change of the velocity's direction
over a window, quasi-statically; for q_x != q_y this is an approximation. Valid for the paper's loop and its
compensated and sampled forms (the non-stalling loop's speed cap is not linear).
"""

from __future__ import annotations

import numpy as np

from ..model.averaging import averaged_jacobian_at_source

__all__ = ["predicted_lag", "source_velocity_and_turn_rate"]

J_PLUS = np.array([[0.0, -1.0], [1.0, 0.0]])


def source_velocity_and_turn_rate(field, t, window: float = 4.0, dt: float = 1e-3, samples: int = 81):
    """(v_s(t) (N, 2), Omega(t) (N,)): the source velocity by central differences, and the turn rate of its
    direction: the least-squares slope of the unwrapped direction angle over ``window`` seconds about t (a
    polyline turns at its vertices only; the slope spreads that over the window). 0 where it is still."""
    t = np.atleast_1d(np.asarray(t, dtype=float))

    def velocity(tt):
        a = np.column_stack(field.source_position(tt - dt))
        b = np.column_stack(field.source_position(tt + dt))
        return (b - a) / (2.0 * dt)

    v = velocity(t)
    offsets = np.linspace(-window / 2, window / 2, samples)
    omega = np.zeros(len(t))
    for i, ti in enumerate(t):
        w = velocity(ti + offsets)
        moving = np.hypot(*w.T) > 0
        if moving.sum() >= 2:
            angle = np.unwrap(np.arctan2(w[moving, 1], w[moving, 0]))
            omega[i] = np.polyfit(offsets[moving], angle, 1)[0]
    return v, omega


def predicted_lag(scenario, t, window: float = 4.0) -> np.ndarray:
    """The averaged loop's steady error E(t) = (A(p_s(t)) - Omega(t) J+)^(-1) v_s(t) (N, 2) [m] for the
    scenario's moving source (its known map, k > 0); 0 where the source is still, NaN where it is not in
    the map's free space (beta(p_s) <= 0: no minimum of phi to follow; a validated scenario's path never
    is)."""
    if scenario.esc.loop.normalized:
        raise ValueError("predicted_lag: the non-stalling loop's speed cap is not linear; use the paper's loop")
    m = scenario.make_obstacle_map()
    if m.k <= 0:
        raise ValueError("predicted_lag: needs k > 0 (a map with phi's Hessian at the source)")
    field = scenario.make_source_field()
    e = scenario.esc
    v, omega = source_velocity_and_turn_rate(field, t, window)
    out = np.zeros_like(v)
    for i, ti in enumerate(np.atleast_1d(t)):
        if not np.any(v[i]):
            continue
        ps = field.source_position(float(ti))
        beta = float(m.beta(ps[0], ps[1]))
        if not beta > 0:
            out[i] = np.nan
            continue
        A = averaged_jacobian_at_source(e.omega, e.alpha, e.C, e.h, field.q, beta, m.k, e.demodulation_phase)
        out[i] = np.linalg.solve(A - omega[i] * J_PLUS, v[i])
    return out
