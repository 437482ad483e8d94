"""The attenuating dither: an amplitude alpha(t) that the loop's own measurement drives down at the source,
scalar-generic (float, AutoDiffXd, Expression).

The loop (``systems.esc.attenuating_integrator``), with the high-passed measurement e and the paper's
amplitude alpha_max (``esc.alpha``), also the amplitude at the start::

    nu     = (alpha_max / alpha) e                  the normalised measurement (scaled; e itself if unscaled)
    p_hat' = C z(omega t) nu                         the paper's demodulation, of nu
    s'     = omega_l (min(nu^2, s_cap) - s)           a first-order low-pass of nu^2
    alpha' = -lambda (alpha - a(s)),   a(s) = min(alpha_max, alpha_min + kappa s)
    q_ref  = p_hat + alpha z,   v_ref = p_hat' + alpha z' + alpha' z

Why nu and not e. Near p the probe reads y = phi(p + alpha z) = phi(p) + alpha grad phi . z + O(alpha^2), so
e ~ alpha |F| grad phi . z(omega t + theta) (|F| = omega / sqrt(omega^2 + h^2), theta = atan(h/omega)):
demodulating e gives the averaged field (C alpha |F| / 2) R(phase - theta) grad phi, a gain proportional to
alpha, which would vanish as the amplitude does (at alpha_min the centre would converge alpha_max / alpha_min
times slower). nu = (alpha_max / alpha) e has the dither component alpha_max |F| grad phi . z whatever alpha
is: the averaged field is the paper's at alpha_max, ``averaging.averaged_matrix(omega, alpha_max, ...)``,
and the averaged gain K = C alpha_max omega^2 / (2 (omega^2 + h^2)) does not depend on alpha. The price: nu
carries all that is not the dither's response (the washout's residue of the centre's own motion, noise)
times alpha_max / alpha.

Why the mean square of nu. Its average is (alpha_max^2 / 2) sum_i |F(omega_i)|^2 (d phi / d p_i)^2 (to first
order in alpha; ``mean_square_of_nu``): a measure of |grad phi| that does not depend on alpha (e^2 would, as
alpha^2, and a(s) would then feed back on itself: alpha = alpha_min + kappa c alpha^2 has an unstable large
root). It vanishes at the source and nowhere else in the free space but at the saddles (Theorem 1), so the
amplitude comes down exactly where the centre has arrived, whenever that is (an open-loop decay, kappa = 0,
must be tuned to the arrival time instead). Its cap s_cap = 2 (alpha_max - alpha_min) / kappa (where a(s)
is alpha_max already) keeps s, and with it alpha'', bounded, for the certified clearance's bound on the
probe's acceleration; s(0) = s_cap / 2, so that the run starts at the paper's amplitude.

With kappa = 0 the amplitude does not read the measurement: alpha(t) = alpha_min + (alpha_max - alpha_min)
exp(-lambda t), an exponential amplitude decay (the baseline of cernml-extremum-seeking, whose amplitude
decays by a constant factor per step); ``scaled = False`` demodulates e itself, the step shrinking with the
amplitude, as there.

The averaged model (``averaged_attenuating_field``), on (p_av, alpha, s)::

    p_av'  = M(alpha_eff) grad phi(p_av),   alpha_eff = alpha_max (scaled) or alpha (unscaled)
    s'     = omega_l (min(mean_square_of_nu, s_cap) - s)   (the cap taken on the mean: exact where it is inactive)
    alpha' = -lambda (alpha - a(s))

At the source (p*, alpha_min, 0): grad phi = 0 and d(mean square)/dp = alpha_eff^2 |F|^2 grad^2 phi grad phi = 0,
and p_av' does not depend on (alpha, s) there (scaled) or only through alpha grad phi = 0 (unscaled), so the
Jacobian is block triangular: M(alpha_eff) grad^2 phi(p*) on p_av (for the scaled loop the paper's own), and
[[-lambda, lambda kappa], [0, -omega_l]] on (alpha, s): the eigenvalues eig(M grad^2 phi), -lambda and
-omega_l (``attenuating_eigenvalues``). The O(alpha^2) terms of the mean square (the 2 omega harmonic of
the deviatoric Hessian, zero for the paper's q_x = q_y) are left out of the model.
"""

from __future__ import annotations

import numpy as np
import pydrake.math as dmath

from .averaging import averaged_jacobian_at_source, averaged_matrix
from .dither import THIRD_AXIS_RATIO

__all__ = ["amplitude_rate", "amplitude_target", "capped_square", "attenuating_eigenvalues", "averaged_attenuating_field",
           "mean_square_of_nu", "normalized_measurement", "s_cap", "s_start"]


def s_cap(alpha_min: float, alpha_max: float, kappa: float) -> float:
    """The cap on the low-pass's input, 2 (alpha_max - alpha_min) / kappa (0 for kappa = 0: s stays 0)."""
    return 2.0 * (alpha_max - alpha_min) / kappa if kappa > 0 else 0.0


def s_start(alpha_min: float, alpha_max: float, kappa: float) -> float:
    """s(0) = s_cap / 2, where a(s) = alpha_max: the run starts as the paper's loop."""
    return 0.5 * s_cap(alpha_min, alpha_max, kappa)


def capped_square(nu, cap: float):
    """min(nu^2, cap), the low-pass filter's input (0 for cap = 0: kappa = 0 reads no measurement)."""
    if cap == 0.0:
        return 0.0
    if isinstance(nu, (float, int, np.floating)):
        return min(nu * nu, cap)
    return dmath.min(nu * nu, cap)


def normalized_measurement(e, alpha, alpha_max: float, scaled: bool = True):
    """nu = (alpha_max / alpha) e (scaled), or e."""
    return (alpha_max / alpha) * e if scaled else e


def amplitude_target(s, alpha_min: float, alpha_max: float, kappa: float):
    """a(s) = min(alpha_max, alpha_min + kappa s)."""
    if isinstance(s, (float, int, np.floating)):
        return min(alpha_max, alpha_min + kappa * s)
    return dmath.min(alpha_max, alpha_min + kappa * s)


def amplitude_rate(alpha, s, alpha_min: float, alpha_max: float, kappa: float, rate: float):
    """alpha' = -lambda (alpha - a(s))."""
    return -rate * (alpha - amplitude_target(s, alpha_min, alpha_max, kappa))


def mean_square_of_nu(omega: float, alpha_eff: float, h: float, g) -> float:
    """The average of nu^2 on a gradient g (n = len(g)), to first order in the amplitude:
    (alpha_eff^2 / 2) sum_i |F(omega_i)|^2 g_i^2, |F(w)|^2 = w^2 / (w^2 + h^2)."""
    w = [omega, omega, THIRD_AXIS_RATIO * omega][: len(g)]
    return 0.5 * alpha_eff**2 * sum(wi * wi / (wi * wi + h * h) * gi * gi for wi, gi in zip(w, g))


def averaged_attenuating_field(esc, grad, n: int):
    """The averaged loop's field x -> x' on x = (p_av (n), alpha, s), with ``grad(p)`` the gradient of phi
    and ``esc`` the EscConfig (its loop an ``Attenuating``)."""
    loop = esc.loop
    cap = s_cap(loop.alpha_min, esc.alpha, loop.kappa)

    def f(x):
        p, alpha, s = np.asarray(x[:n], dtype=float), float(x[n]), float(x[n + 1])
        a_eff = esc.alpha if loop.scaled else alpha
        g = np.asarray(grad(p), dtype=float)
        M = averaged_matrix(esc.omega, a_eff, esc.C, esc.h, esc.demodulation_phase, n, esc.demodulation_phases(n)[-1])
        ds = loop.lpf * (min(mean_square_of_nu(esc.omega, a_eff, esc.h, g), cap) - s)
        return np.r_[M @ g, amplitude_rate(alpha, s, loop.alpha_min, esc.alpha, loop.kappa, loop.rate), ds]
    return f


def attenuating_eigenvalues(esc, q, beta_at_source: float, k: float) -> tuple[np.ndarray, np.ndarray]:
    """(A, its eigenvalues sorted by real part): the averaged loop's closed-form Jacobian at the source,
    blockdiag(M(alpha_eff) grad^2 phi(p*), [[-lambda, lambda kappa], [0, -omega_l]])."""
    loop, n = esc.loop, len(q)
    a_eff = esc.alpha if loop.scaled else loop.alpha_min
    A = np.zeros((n + 2, n + 2))
    A[:n, :n] = averaged_jacobian_at_source(esc.omega, a_eff, esc.C, esc.h, q, beta_at_source, k,
                                            esc.demodulation_phase, esc.demodulation_phases(n)[-1])
    A[n:, n:] = [[-loop.rate, loop.rate * loop.kappa], [0.0, -loop.lpf]]
    ev = np.linalg.eigvals(A).astype(complex)
    return A, ev[np.lexsort((ev.imag, ev.real))]
