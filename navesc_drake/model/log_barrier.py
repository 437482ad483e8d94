"""The log-barrier transform of the measured navigation function, for the non-stalling ESC.

    psi = -log(1 - y + delta),      grad psi = grad phi / (1 - y + delta),      delta = 1e-12 (our choice)

with 1 - y clipped at 0, so that a probe inside an obstacle of the map reads the finite psi = -log(delta);
``phi_from_psi`` inverts it. Scalar-generic (pydrake.math).
"""

from __future__ import annotations

import numpy as np
import pydrake.math as dmath

__all__ = ["DELTA", "barrier_gap", "phi_from_psi", "psi"]

DELTA = 1e-12  # our choice: psi <= -log(1e-12) = 27.6, far above the psi of any point the loop visits


def barrier_gap(y):
    """1 - y + delta, with 1 - y clipped at 0."""
    return dmath.max(1.0 - y, 0.0) + DELTA


def psi(y):
    """psi = -log(1 - y + delta)."""
    return -dmath.log(barrier_gap(y))


def phi_from_psi(psi_values: np.ndarray) -> np.ndarray:
    """y = 1 + delta - exp(-psi), the inverse of ``psi`` where 1 - y >= 0 (numpy arrays)."""
    return 1.0 + DELTA - np.exp(-psi_values)
