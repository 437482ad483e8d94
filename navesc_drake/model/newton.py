"""The Newton-based ESC's perturbation and demodulation (Ghaffari, Krstic, Nesic, "Multivariable Newton-based
extremum seeking", Automatica 48, 2012), scalar-generic (and on numpy arrays of t), in real time t.

The paper's loop, with the perturbation S(t) (the probe at p_hat + a S(t)) and the high-passed measurement
y_hp = e:

    G      = M(t) e                        the gradient estimate
    H^     = N(t) e                        the Hessian estimate
    Gamma' = omega_r Gamma - omega_r Gamma H^ Gamma      (the Riccati filter: Gamma estimates H^-1)
    p_hat' = -K Gamma G

with, for the perturbations a_i sin(omega_i t) on each axis, M_i = (2 / a_i) sin(omega_i t),
N_ii = (16 / a_i^2)(sin^2(omega_i t) - 1/2), N_ij = (4 / (a_i a_j)) sin(omega_i t) sin(omega_j t). Near the
optimum Gamma -> H^-1 and the averaged error obeys e' = -K e, whatever the Hessian.

Why not the package's own dither. In the plane the package dithers on a circle, z = (sin tau, -cos tau),
tau = omega t. For a quadratic map, y = phi(p) + a g.z + (a^2 / 2) z^T H z with

    z z^T = I / 2 + (1/2) [[-cos 2 tau, -sin 2 tau], [-sin 2 tau, cos 2 tau]],

so y = phi(p) + a^2 tr H / 4 + a g.z - (a^2 / 4)(H_xx - H_yy) cos 2 tau - (a^2 / 2) H_xy sin 2 tau. The
harmonic at 2 omega carries the deviatoric part of H only (the xy entry demodulates with
sin tau (-cos tau) = -sin(2 tau) / 2, the diagonal ones with cos 2 tau), and the best N for that dither,

    N_circle(tau) = (4 / a^2) [[-cos 2 tau, -sin 2 tau], [-sin 2 tau, cos 2 tau]],

averages N_circle y to H - (tr H / 2) I exactly (``circle_demodulation``; a test checks it). The trace
sits in the constant term beside phi(p) itself, and no N recovers it: for H = c I (the paper's q_x = q_y,
at the source) the dither circle is a level set of the quadratic and y is constant. The Newton loop
therefore perturbs each axis at its own frequency, as the paper does:

    S(t) = (sin omega_1 t, -cos omega_2 t, sin omega_3 t),   omega_i = r_i omega,   r = NEWTON_RATIOS = (1, 1.5, 2.25)

(the planar pair the first two; S(0) = z(0) = (0, -1[, 0]), so the robot starts where it does under every
loop). In the form S_i = sin(theta_i), theta_i = omega_i t + psi_i (psi_2 = -pi/2), the quadratic response is

    (a^2 / 2) S^T H S = (a^2 / 4) tr H - (a^2 / 4) sum_i H_ii cos 2 theta_i
                        + (a^2 / 2) sum_{i<j} H_ij [cos(theta_j - theta_i) - cos(theta_i + theta_j)].

The ratios are chosen so that the frequencies r_i, 2 r_i, r_i + r_j, r_j - r_i are all distinct and no r_i
is a third-order combination (3 r_j, 2 r_j +- r_k, r_i +- r_j +- r_k) of the others: each gradient
demodulation averages only its own term, and each Hessian demodulation its own term of the quadratic
response (the plane's common period is 4 pi / omega, the space's 8 pi / omega). The Hessian's are not
clean at third order: 2 r_2 - r_1 = 2 r_1, 2 r_1 - r_2 = r_2 - r_1 and, in space, 2 r_3 - r_2 = 2 r_2, so
for a map that is not quadratic H^ carries an O(a grad^3 phi) bias (none for a quadratic; near the source
grad^3 phi is small). The lowest frequency that carries information, r_2 - r_1 = 0.5 omega, is the paper's
filter cut-off h = omega / 2 itself (gain 1 / sqrt 2, which the demodulation divides out).

The filter. e is y through s / (s + h), which passes a component at nu with gain |F(nu)| = nu / sqrt(nu^2 +
h^2) and lead lambda(nu) = atan(h / nu). The paper's M and N assume it passes the perturbation unchanged;
we demodulate each term with the filter's response at its own frequency (our choice), so that the
averages are exact for any h::

    M_i    = (2 / (a |F(omega_i)|)) sin(theta_i + lambda(omega_i))
    N_ii   = -(8 / (a^2 |F(2 omega_i)|)) cos(2 theta_i + lambda(2 omega_i))
    N_ij   = (2 / a^2) [cos(theta_j - theta_i + lambda(nu_-)) / |F(nu_-)| - cos(theta_i + theta_j + lambda(nu_+)) / |F(nu_+)|],
             nu_- = omega_j - omega_i, nu_+ = omega_i + omega_j    (i < j)

With h = 0 these are the paper's: N_ii = -(8 / a^2) cos 2 theta_i = (16 / a^2)(sin^2 theta_i - 1/2) and
N_ij = (4 / a^2) sin theta_i sin theta_j. Averaged over the common period, M e -> grad phi and N e -> grad^2
phi (exactly for a quadratic map).

Away from the source. grad^2 phi of a navigation function is indefinite almost everywhere but near the
source (in the paper's five-disc world every point with phi < 0.287 has it positive definite; 0.266 for
the spheres), and there the filtered Hessian estimate passes through singular matrices, where Gamma, its
inverse, escapes to infinity in finite time (Gamma' = omega_r (Gamma - Gamma H^ Gamma) is exactly
d/dt of the inverse of H_f, H_f' = omega_r (H^ - H_f)). The loop is therefore the paper's only where the
measurement says it is near the source (our choice): with the gate sigma(y) = s^2 (3 - 2 s),
s = clamp((phi_off - y) / (phi_off - phi_on), 0, 1) (``newton_gate``: 1 for y <= phi_on, 0 for y >= phi_off),

    Gamma' = sigma omega_r (Gamma - Gamma H^ Gamma) + (1 - sigma) omega_r (gamma0 I - Gamma),

so that above phi_off Gamma relaxes to its prior gamma0 I and p_hat' = -K gamma0 G is a gradient descent
(with the Newton loop's own perturbation), and below phi_on (around the source, sigma = 1 exactly) it is
the paper's loop.

The averaged Newton loop (``newton_averaged_eigenvalues``): p_av' = -K Gamma_av grad phi(p_av),
Gamma_av' = omega_r (Gamma_av - Gamma_av grad^2 phi(p_av) Gamma_av). At the source (p*, H^-1), with
H = grad^2 phi(p*), it is block triangular: dp' = -K dp (grad phi(p*) = 0, Gamma H = I) and
dGamma' = -omega_r dGamma - omega_r Gamma (grad^3 phi . dp) Gamma: the eigenvalues are -K (n times) and
-omega_r (n(n+1)/2 times, Gamma symmetric), independent of H.
"""

from __future__ import annotations

import math

import numpy as np

from .scalar import clamp, cos, sin

__all__ = [
    "NEWTON_RATIOS", "circle_demodulation", "newton_gate", "filter_response", "gamma_entries", "gamma_matrix",
    "newton_averaged_eigenvalues", "newton_demodulation", "newton_frequencies", "newton_period",
    "newton_perturbation", "newton_perturbation_rate", "newton_phases", "symmetric_size",
]

NEWTON_RATIOS = (1.0, 1.5, 2.25)  # our choice: omega_i / omega of the Newton loop's axes (see the docstring)


def newton_frequencies(omega: float, n: int = 2) -> tuple:
    """omega_i = r_i omega of the n axes."""
    return tuple(r * omega for r in NEWTON_RATIOS[:n])


def newton_phases(n: int = 2) -> tuple:
    """psi_i of S_i = sin(omega_i t + psi_i): (0, -pi/2, 0): S = (sin, -cos, sin)."""
    return (0.0, -0.5 * math.pi, 0.0)[:n]


def newton_period(omega: float, n: int = 2) -> float:
    """The common period of S and of the demodulation: 4 pi / omega in the plane, 8 pi / omega in space."""
    return 4.0 * math.pi / omega if n == 2 else 8.0 * math.pi / omega


def symmetric_size(n: int) -> int:
    """n (n + 1) / 2, the entries of a symmetric n x n matrix (Gamma's state)."""
    return n * (n + 1) // 2


def _pairs(n: int):
    return [(i, j) for i in range(n) for j in range(i, n)]


def gamma_matrix(entries, n: int):
    """The symmetric n x n matrix (nested lists) of its upper triangle, row by row."""
    out = [[None] * n for _ in range(n)]
    for (i, j), v in zip(_pairs(n), entries):
        out[i][j] = out[j][i] = v
    return out


def gamma_entries(matrix, n: int) -> list:
    """The upper triangle, row by row, of a symmetric n x n matrix."""
    return [matrix[i][j] for i, j in _pairs(n)]


def filter_response(nu: float, h: float) -> tuple[float, float]:
    """(|F(nu)|, lambda(nu)) of the washout s / (s + h) at nu > 0: nu / sqrt(nu^2 + h^2) and atan(h / nu)."""
    return nu / math.hypot(nu, h), math.atan2(h, nu)


def newton_perturbation(omega: float, t, n: int = 2) -> tuple:
    """S(t) = (sin omega_1 t, -cos omega_2 t[, sin omega_3 t])."""
    w = newton_frequencies(omega, n)
    out = (sin(w[0] * t), -cos(w[1] * t))
    return out if n == 2 else out + (sin(w[2] * t),)


def newton_perturbation_rate(omega: float, t, n: int = 2) -> tuple:
    """dS/dt = (omega_1 cos omega_1 t, omega_2 sin omega_2 t[, omega_3 cos omega_3 t])."""
    w = newton_frequencies(omega, n)
    out = (w[0] * cos(w[0] * t), w[1] * sin(w[1] * t))
    return out if n == 2 else out + (w[2] * cos(w[2] * t),)


def newton_demodulation(omega: float, alpha: float, h: float, t, n: int = 2):
    """(M(t), N(t)): the gradient demodulation (n) and the Hessian demodulation (its upper triangle, row by
    row, n (n + 1) / 2), each term divided by the filter's response at its frequency (h = 0: the paper's)."""
    w, psi = newton_frequencies(omega, n), newton_phases(n)
    theta = [w[i] * t + psi[i] for i in range(n)]
    M = []
    for i in range(n):
        gain, lead = filter_response(w[i], h)
        M.append((2.0 / (alpha * gain)) * sin(theta[i] + lead))
    N = []
    for i, j in _pairs(n):
        if i == j:
            gain, lead = filter_response(2.0 * w[i], h)
            N.append((-8.0 / (alpha * alpha * gain)) * cos(2.0 * theta[i] + lead))
            continue
        g_minus, l_minus = filter_response(w[j] - w[i], h)
        g_plus, l_plus = filter_response(w[i] + w[j], h)
        N.append((2.0 / (alpha * alpha)) * (cos(theta[j] - theta[i] + l_minus) / g_minus
                                            - cos(theta[i] + theta[j] + l_plus) / g_plus))
    return M, N


def circle_demodulation(omega: float, alpha: float, t) -> np.ndarray:
    """N_circle(tau) = (4 / a^2) [[-cos 2 tau, -sin 2 tau], [-sin 2 tau, cos 2 tau]]: for the package's
    planar dither z = (sin tau, -cos tau) (no filter), the N whose average with the quadratic response
    recovers H - (tr H / 2) I, all of H that dither carries."""
    c, s = math.cos(2.0 * omega * t), math.sin(2.0 * omega * t)
    return (4.0 / alpha**2) * np.array([[-c, -s], [-s, c]])


def newton_gate(y, phi_on: float, phi_off: float):
    """sigma(y) = s^2 (3 - 2 s), s = clamp((phi_off - y) / (phi_off - phi_on), 0, 1): 1 at and below phi_on,
    0 at and above phi_off, C^1 between (scalar-generic)."""
    s = clamp((phi_off - y) / (phi_off - phi_on), 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


def newton_averaged_eigenvalues(K: float, omega_r: float, n: int = 2) -> np.ndarray:
    """The averaged Newton loop's eigenvalues at the source, ascending: -K (n times), -omega_r (n (n + 1) / 2
    times)."""
    return np.sort(np.array([-float(K)] * n + [-float(omega_r)] * symmetric_size(n)))
