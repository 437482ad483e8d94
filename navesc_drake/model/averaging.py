"""Closed forms of the averaged ESC loop (the paper's appendix, in real time t).

    p_av' = K [I + (h/omega) J] grad phi(p_av),   K = C alpha omega^2 / (2 (omega^2 + h^2)),   J = [[0, 1], [-1, 0]]

(the appendix writes it in tau = omega t, which divides the right-hand side by omega, and with -C, C > 0).
At the source p*, grad^2 phi(p*) = beta(p*)^(-1/k) diag(2 q_x, 2 q_y), so the linearisation is
A = K [I + (h/omega) J] grad^2 phi(p*).

In space the third axis, dithered alone at omega_3 (``model.dither``), averages on its own: with the
filter's gain |H_3| = omega_3 / sqrt(omega_3^2 + h^2) and lead theta_3 = atan(h/omega_3), demodulating by
sin(omega_3 t + phase_3) gives p_av,3' = (C alpha |H_3| / 2) cos(phase_3 - theta_3) d phi / d p_3, with no
coupling to the pair (its frequency differs from the pair's): M = blockdiag(M_pair, K_3), and in phase
K_3 = C alpha omega_3^2 / (2 (omega_3^2 + h^2)). The Hessian at the source is beta(p*)^(-1/k) diag(2 q_i).

The non-stalling loop's speed normalisation estimates the mean square of the high-passed measurement,
(alpha |H|)^2 |g|^2 / 2 with |H|^2 = omega^2 / (omega^2 + h^2), starting from the prior s(0) of a gradient of
``PRIOR_GRADIENT``.
"""

from __future__ import annotations

import math

import numpy as np
import pydrake.math as dmath

from .dither import THIRD_AXIS_RATIO

__all__ = [
    "PRIOR_GRADIENT", "averaged_gain", "averaged_jacobian_at_source", "averaged_matrix", "compensated_gain",
    "default_s0", "hessian_at_source",
    "mean_square_of_e", "speed_gain",
]

PRIOR_GRADIENT = 50.0  # our choice: |grad psi| assumed at the start, before s has measured it


def averaged_gain(omega: float, alpha: float, C: float, h: float) -> float:
    """K = C alpha omega^2 / (2 (omega^2 + h^2)), the averaged loop gain in real time."""
    return C * alpha * omega**2 / (2.0 * (omega**2 + h**2))


def averaged_matrix(omega: float, alpha: float, C: float, h: float, phase: float = 0.0, n: int = 2,
                    phase3: float = 0.0) -> np.ndarray:
    """The averaged field's matrix M, p_av' = M grad phi (n x n; in space the third axis's block K_3 beside
    the pair's, at omega_3 with the demodulation phase ``phase3``).

    The filter passes the dither with gain |H| = omega / sqrt(omega^2 + h^2) and lead theta = atan(h/omega),
    so e ~ alpha |H| grad phi . z(tau + theta); demodulating with z(tau + phase) averages to
    M = (C alpha |H| / 2) R(phase - theta), R the rotation. The paper's phase 0 gives K [I + (h/omega) J];
    the compensated phase theta gives K' I with K' = C alpha omega / (2 sqrt(omega^2 + h^2)).
    """
    if phase == 0.0:
        J = np.array([[0.0, 1.0], [-1.0, 0.0]])
        pair = averaged_gain(omega, alpha, C, h) * (np.eye(2) + (h / omega) * J)
    else:
        delta = phase - math.atan2(h, omega)
        c, s = math.cos(delta), math.sin(delta)
        pair = compensated_gain(omega, alpha, C, h) * np.array([[c, -s], [s, c]])
    if n == 2:
        return pair
    w3 = THIRD_AXIS_RATIO * omega
    third = compensated_gain(w3, alpha, C, h) * math.cos(phase3 - math.atan2(h, w3))
    out = np.zeros((3, 3))
    out[:2, :2], out[2, 2] = pair, third
    return out


def compensated_gain(omega: float, alpha: float, C: float, h: float) -> float:
    """K' = C alpha |H| / 2 = C alpha omega / (2 sqrt(omega^2 + h^2)): the averaged gain with the filter's
    lead compensated (K' = K sqrt(1 + h^2 / omega^2))."""
    return C * alpha * omega / (2.0 * math.sqrt(omega**2 + h**2))


def hessian_at_source(q, beta_at_source, k) -> np.ndarray:
    """grad^2 phi(p*) = beta(p*)^(-1/k) diag(2 q_i) (f0 and grad f0 vanish at the source).

    Raises:
        ValueError: if beta(p*) <= 0: the source is not in the free space, where phi has no minimum (a
            negative beta to the power -1/k would be a complex number).
    """
    if not beta_at_source > 0:
        raise ValueError(f"beta(p*) = {beta_at_source:g} <= 0: the source is not in the free space of the map")
    return beta_at_source ** (-1.0 / k) * np.diag([2.0 * qi for qi in q])


def averaged_jacobian_at_source(omega, alpha, C, h, q, beta_at_source, k, phase: float = 0.0,
                                phase3: float = 0.0) -> np.ndarray:
    """The closed form A = M beta(p*)^(-1/k) diag(2 q_i), M = ``averaged_matrix`` (n = len(q))."""
    return averaged_matrix(omega, alpha, C, h, phase, len(q), phase3) @ hessian_at_source(q, beta_at_source, k)


def default_s0(alpha: float) -> float:
    """s(0) = (alpha * 50)^2 / 2, the mean square of e for |grad psi| = 50."""
    return 0.5 * (alpha * PRIOR_GRADIENT) ** 2


def mean_square_of_e(omega: float, alpha: float, h: float, gx, gy):
    """(alpha |H|)^2 |g|^2 / 2: the mean of e^2 for the dither on a gradient g, scalar-generic."""
    return 0.5 * alpha**2 * omega**2 / (omega**2 + h**2) * (gx * gx + gy * gy)


def speed_gain(C: float, V: float, s):
    """1 / sqrt(1 + C^2 s / (2 V^2)), the normalised loop's speed gain on the mean square s of e (taken as 0
    where negative), scalar-generic."""
    return 1.0 / dmath.sqrt(1.0 + C * C * dmath.max(s, 0.0) / (2.0 * V * V))
