"""The unicycle source seekers with a tuned forward speed, scalar-generic (float, AutoDiffXd, Expression):
the gradient law of Zhang, Arnold, Ghods, Siranosian and Krstic (2007) and its Newton version by Todorovski
and Krstic (2025), and their averaged model in rotating coordinates.

The laws command the unicycle's twist (v, Omega) from the washed-out measurement e = J - nu,
nu' = h (J - nu) (the package's HighPassFilter), the dither amplitude a = alpha omega [m/s]:

    v     = C d e sin(omega t) + a cos(omega t),     Omega = omega0,
    d'    = omega_d d (1 - sgn(C) d (8 omega^2 / a^2) e cos(2 omega t))     (Newton; d = 1 for the gradient law)

C < 0 descends J (the package's convention). The papers maximise F with c > 0: C = c, J = F is the line above,
d' = omega_d d (1 - d (8 omega^2 / a^2)(F - nu) cos 2 omega t); minimising J = -F (C = -c) flips both signs.

The averaged model. In the coordinates turning with the heading (theta = omega0 t), the dither's velocity
a cos(omega t) along the heading moves the axle, about the centre c, by the periodic
delta' = a cos(omega t) e_1 - omega0 J delta:

    delta = (a / omega) rho (sin(omega t), (omega0 / omega) cos(omega t)),   rho = omega^2 / (omega^2 - omega0^2),

J the quarter turn: rho times the lag-free, non-turning a / omega along the heading, and a quadrature part
across it. With the wheels' first-order lag G_tau(s) = 1 / (1 + tau s) (a -> a |G_tau|, delayed by
phi_tau) and the washout G_h(s) = s / (s + h), a quadratic J = (H / 2) |x - x*|^2 reads, with
g = grad J . e_theta,

    e = (a / omega) rho |G_tau G_h| g sin(omega t - phi_tau + phi_h)
        - (a^2 / (4 omega^2)) rho |G_tau|^2 |G_h(2 j omega)| H cos(2 omega t - 2 phi_tau + phi_h2) + ...

(the 2 omega term: delta_1^2 + delta_2^2 = (a rho / omega)^2 [1 - (1 - omega0^2 / omega^2) cos 2 omega t] / 2),
and averaging over the fast period 2 pi / omega,

    v_avg = (C d a rho kappa1 / (2 omega)) g,     kappa1 = Re[G_tau(j omega) G_h(j omega)],
    d'_avg = omega_d d (1 - d rho kappa2 H),      kappa2 = Re[G_tau(j omega)^2 G_h(2 j omega)].

So d -> d* = 1 / (rho kappa2 H) (1 / H for an ideal unicycle turning slowly). The centre moves as
c' = -k e_theta e_theta^T (c - x*), k = -C d a rho kappa1 H / (2 omega) > 0, while theta turns. For the
sensor's centre p = c + s e_theta (s: the sensor ahead of the axle), zeta = R(-theta) (p - x*):

    zeta' = A zeta + (0, s omega0),     A = [[-k, omega0], [-omega0, 0]],

with eigenvalues -k / 2 +- sqrt(k^2 / 4 - omega0^2) (trace -k, determinant omega0^2) and equilibrium
zeta* = (s, k s / omega0): with the sensor on the axle (s = 0) the centre converges to x*; with s != 0 the
axle circles x* at radius k s / omega0. For the Newton law at d* the rate k = -C a kappa1 / (2 omega kappa2)
depends on neither H nor rho; for the gradient law (d = 1) it is proportional to H. For k > 2 omega0 the
eigenvalues are real and the slow one, -k / 2 + sqrt(k^2 / 4 - omega0^2) -> -omega0^2 / k, slows as k
grows: the turn, not the gain, then limits the rate.
"""

from __future__ import annotations

import cmath
import math

import pydrake.math as dmath

__all__ = ["averaged_eigenvalues", "averaged_matrix", "averaged_rate", "dither_displacement", "forward_speed",
           "lag_factors", "newton_d_rate", "newton_d_star", "ring_radius",
           "turning_factor", "turn_rate", "heading_dither_offset", "effective_offset",
           "angular_ring_radius", "angular_ring_matrix", "lever", "mean_speed_factor"]


def forward_speed(C, d, e, a, omega, t):
    """v = C d e sin(omega t) + a cos(omega t)."""
    return C * d * e * dmath.sin(omega * t) + a * dmath.cos(omega * t)


def newton_d_rate(omega_d, d, e, a, omega, t, sign):
    """d' = omega_d d (1 - sign d (8 omega^2 / a^2) e cos(2 omega t)), sign = sgn(C)."""
    return omega_d * d * (1.0 - sign * d * (8.0 * omega * omega / (a * a)) * e * dmath.cos(2.0 * omega * t))


def turning_factor(omega: float, omega0: float) -> float:
    """rho = omega^2 / (omega^2 - omega0^2): the turning dither's amplitude along the heading over a / omega."""
    return omega * omega / (omega * omega - omega0 * omega0)


def dither_displacement(a, omega, t, omega0: float = 0.0) -> tuple:
    """(along, across) the heading: the lag-free turning dither's displacement about its centre,
    (a rho / omega) (sin(omega t), (omega0 / omega) cos(omega t))."""
    amplitude = (a / omega) * turning_factor(omega, omega0)
    return amplitude * dmath.sin(omega * t), amplitude * (omega0 / omega) * dmath.cos(omega * t)


def lag_factors(omega: float, h: float, tau: float) -> tuple[float, float]:
    """(kappa1, kappa2) = (Re[G_tau(j w) G_h(j w)], Re[G_tau(j w)^2 G_h(2 j w)]), G_tau = 1 / (1 + tau s),
    G_h = s / (s + h): the factors the wheel lag and the washout put on the gradient and Hessian estimates."""
    g_tau = 1.0 / (1.0 + 1j * omega * tau)
    g_h = lambda s: s / (s + h)  # noqa: E731
    return (g_tau * g_h(1j * omega)).real, (g_tau**2 * g_h(2j * omega)).real


def newton_d_star(H: float, omega: float, h: float, tau: float = 0.0, omega0: float = 0.0) -> float:
    """d* = 1 / (rho kappa2 H), where the averaged d' vanishes."""
    return 1.0 / (turning_factor(omega, omega0) * lag_factors(omega, h, tau)[1] * H)


def averaged_rate(C: float, alpha: float, H: float, omega: float, h: float, tau: float = 0.0,
                  newton: bool = False, omega0: float = 0.0) -> float:
    """k = -C d alpha rho kappa1 H / 2 (alpha = a / omega), d = d* for the Newton law, 1 for the gradient law."""
    kappa1 = lag_factors(omega, h, tau)[0]
    d = newton_d_star(H, omega, h, tau, omega0) if newton else 1.0
    return -C * d * alpha * turning_factor(omega, omega0) * kappa1 * H / 2.0


def averaged_matrix(k: float, omega0: float) -> list[list[float]]:
    """A = [[-k, omega0], [-omega0, 0]]: the averaged centre in the coordinates turning with the heading."""
    return [[-k, omega0], [-omega0, 0.0]]


def averaged_eigenvalues(k: float, omega0: float) -> tuple[complex, complex]:
    """-k / 2 +- sqrt(k^2 / 4 - omega0^2), the eigenvalues of ``averaged_matrix``."""
    root = cmath.sqrt(k * k / 4.0 - omega0 * omega0)
    return -k / 2.0 + root, -k / 2.0 - root


def ring_radius(k: float, omega0: float, sensor_offset: float) -> float:
    """The axle's circle about x* at the averaged equilibrium: k s / omega0."""
    return abs(k * sensor_offset / omega0) if math.isfinite(k) else math.inf


# -- the angular-velocity seeker (Cochran, Krstic 2009) ------------------------------------------------------

def turn_rate(C, e, amplitude, omega, t):
    """Omega = amplitude omega cos(omega t) + C e sin(omega t) (the forward speed is constant)."""
    return amplitude * omega * dmath.cos(omega * t) + C * e * dmath.sin(omega * t)


def heading_dither_offset(speed: float, amplitude: float, omega: float, t):
    """The lag-free heading dither theta_d = amplitude sin(omega t) moves the axle across its heading by
    -(speed amplitude / omega) cos(omega t) (to first order in the amplitude)."""
    return -(speed * amplitude / omega) * dmath.cos(omega * t)


def lever(sensor_offset: float, speed: float, omega: float, h: float, tau: float) -> complex:
    """X = (s - j V / omega) G_tau(j omega) G_h(j omega): the complex lever from the heading's oscillation to the
    washed-out measurement's, per unit of grad J . n (the sensor s ahead of the axle swings by s theta_d
    across the heading, the axle by the integral of V theta_d; the wheels' lag and the washout on the way)."""
    g = (1.0 / (1.0 + 1j * omega * tau)) * (1j * omega / (1j * omega + h))
    return (sensor_offset - 1j * speed / omega) * g


def effective_offset(sensor_offset: float, speed: float, omega: float, h: float, tau: float) -> float:
    """R_eff = Re[X] (``lever``): the sensor's lever across the heading as the demodulation sees it."""
    return lever(sensor_offset, speed, omega, h, tau).real


def mean_speed_factor(amplitude: float, omega: float, tau: float) -> float:
    """J0(a |G_tau(j omega)|), G_tau = 1 / (1 + j omega tau): the heading dither's share of the mean speed,
    V_bar = V J0(a |G_tau|), and of the sensor's mean offset, s_bar = s J0(a |G_tau|)."""
    from scipy.special import j0

    return float(j0(amplitude * abs(1.0 / (1.0 + 1j * omega * tau))))


def angular_ring_radius(C: float, speed: float, amplitude: float, H: float, omega: float, h: float,
                        sensor_offset: float, tau: float = 0.0) -> float:
    """The averaged ring's radius sqrt(V_bar / (|kappa| H)) about the source, for J = (H / 2) |x - x*|^2.

    Averaged over 2 pi / omega, the axle's mean r_bar moves at V_bar = V J0(a |G_tau|) along the mean
    heading theta_bar, which turns as theta_bar' = kappa grad J . n, kappa = (C a / 2) R_eff
    (``effective_offset``), n the heading's left normal. A circle about the source of radius rho, the
    source on its left, has theta_bar' = V_bar / rho and grad J . n = -H rho; on its right the signs of both
    flip. Either way rho^2 = V_bar / (-kappa H), which needs kappa < 0 (C < 0 descends); inf otherwise."""
    kappa = C * amplitude * effective_offset(sensor_offset, speed, omega, h, tau) / 2.0
    if not kappa < 0:
        return math.inf
    return math.sqrt(speed * mean_speed_factor(amplitude, omega, tau) / (-kappa * H))


def angular_ring_matrix(C: float, speed: float, amplitude: float, H: float, omega: float, h: float,
                        sensor_offset: float, tau: float = 0.0) -> list[list[float]]:
    """The averaged loop linearised about its ring, in (delta rho, delta beta, delta nu): rho the axle's mean
    distance to the source, beta its mean heading from the outward radius, nu the washout's state.

    The turn-rate command Omega = a omega cos(omega t) + C xi sin(omega t) carries, besides the dither, the
    slow part xi_s = J_s - nu of the washed-out measurement (J_s: J at the sensor's mean, (H / 2)(rho^2 +
    s_bar^2 + 2 rho s_bar cos beta), s_bar = s J0(a |G_tau|)). It adds -(C xi_s / omega) cos(omega t) to the
    heading's oscillation, and through the lever X = R_eff + j I_eff (``lever``) the demodulation sees it:

        theta_bar' = (C / 2) (grad J . n) (a R_eff + (C xi_s / omega) I_eff),   nu' = h xi_s,

    with grad J . n = -H rho sin beta. On the ring xi_s = 0 (rho*, ``angular_ring_radius``); about it, with
    K = -kappa H and g = -C^2 H rho* I_eff / (2 omega),

        [[0, -V_bar, 0], [2 K + g H rho*, -g H rho* s_bar, -g], [h H rho*, -h H rho* s_bar, -h]]

    (the first-order ring's [[0, -V_bar], [2 K, 0]], neutral, and the washout's coupling, of order C^2 V / omega^2,
    which damps it: the true loop's damping). inf entries where there is no ring."""
    rho = angular_ring_radius(C, speed, amplitude, H, omega, h, sensor_offset, tau)
    if not math.isfinite(rho):
        return [[math.inf] * 3 for _ in range(3)]
    X = lever(sensor_offset, speed, omega, h, tau)
    K = -C * amplitude * X.real * H / 2.0
    mean = mean_speed_factor(amplitude, omega, tau)
    v_bar, s_bar = speed * mean, sensor_offset * mean
    g = -C * C * H * rho * X.imag / (2.0 * omega)
    return [[0.0, -v_bar, 0.0],
            [2.0 * K + g * H * rho, -g * H * rho * s_bar, -g],
            [h * H * rho, -h * H * rho * s_bar, -h]]
