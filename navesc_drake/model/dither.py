"""The dither of the ESC loop and what the three integrators build from it, scalar-generic.

With the dither phase tau = omega t, in the plane:

    z(tau)       = (sin tau, -cos tau)                    the dither direction
    q_ref        = p_hat + alpha z(omega t)               the probe reference
    v_ref        = p_hat' + alpha omega (cos tau, sin tau)  its velocity d q_ref / dt

In space (n = 3, the length of p_hat) the planar pair is kept and a third axis is dithered at
omega_3 = THIRD_AXIS_RATIO omega: z = (sin omega t, -cos omega t, sin omega_3 t). Averaging the loop to a
gradient flow needs the three components mutually uncorrelated over a common period, and the products
of two with the third (the Hessian's terms in the measurement) uncorrelated with each: omega_3 not in
{omega / 2, omega, 2 omega} (sin omega_3 t against sin^2 omega t = (1 - cos 2 omega t) / 2, sin omega t
against sin^2 omega_3 t, and sin omega t cos omega t against sin omega_3 t). omega_3 = 1.5 omega meets
them all, with the common period 4 pi / omega (two planar periods), and stays as far from omega and from
2 omega as the ratios allow; the high-pass filter (cut-off h < omega) passes it with more gain than omega.

the demodulation direction z(omega t + phase) (phase 0 in the paper; atan(h/omega) for the
phase-compensated loop, which cancels the high-pass filter's lead), and the anti-windup cap of the centre's speed, v -> v / max(1, |v| / v_max), for a robot that cannot follow
a fast centre (v_max None: no cap).
"""

from __future__ import annotations

import math

import pydrake.math as dmath

from .scalar import total

__all__ = ["THIRD_AXIS_RATIO", "capped", "dither", "dither_frequencies", "loop_period", "max_dither_acceleration",
           "max_dither_norm", "max_dither_speed", "reference", "reference_velocity"]

THIRD_AXIS_RATIO = 1.5  # our choice: omega_3 / omega in space (see the module's docstring)


def dither_frequencies(omega: float, n: int = 2) -> tuple:
    """The frequencies of the dither's components: omega for the planar pair, omega_3 for a third axis."""
    return (omega, omega) if n == 2 else (omega, omega, THIRD_AXIS_RATIO * omega)


def max_dither_speed(omega: float, alpha: float, n: int = 2) -> float:
    """max_t |alpha dz/dt|: alpha omega in the plane, alpha sqrt(omega^2 + omega_3^2) in space."""
    return alpha * omega if n == 2 else alpha * math.hypot(omega, THIRD_AXIS_RATIO * omega)


def loop_period(omega: float, n: int = 2) -> float:
    """The period of the dither (and of the loop): 2 pi / omega in the plane, 4 pi / omega in space (the
    common period of omega and omega_3 = 1.5 omega)."""
    return 2.0 * math.pi / omega if n == 2 else 4.0 * math.pi / omega


def max_dither_acceleration(omega: float, alpha: float, n: int = 2) -> float:
    """max_t |alpha d^2z/dt^2|: alpha omega^2 in the plane, alpha sqrt(omega^4 + omega_3^4) in space."""
    return alpha * omega**2 if n == 2 else alpha * math.hypot(omega**2, (THIRD_AXIS_RATIO * omega) ** 2)


def max_dither_norm(n: int = 2) -> float:
    """max_t |z|: 1 in the plane, sqrt(2) in space."""
    return 1.0 if n == 2 else math.sqrt(2.0)


def dither(omega: float, t, phase: float = 0.0, n: int = 2, phase3: float = 0.0):
    """z(omega t + phase) = (sin(omega t + phase), -cos(omega t + phase)), and in space the third axis
    sin(omega_3 t + phase3)."""
    tau = omega * t if phase == 0.0 else omega * t + phase
    if n == 2:
        return dmath.sin(tau), -dmath.cos(tau)
    tau3 = THIRD_AXIS_RATIO * omega * t
    return dmath.sin(tau), -dmath.cos(tau), dmath.sin(tau3 if phase3 == 0.0 else tau3 + phase3)


def reference(p_hat, omega: float, alpha: float, t):
    """q_ref = p_hat + alpha z(omega t) (n = len(p_hat))."""
    return tuple(p + alpha * z for p, z in zip(p_hat, dither(omega, t, n=len(p_hat))))


def reference_velocity(p_hat_dot, omega: float, alpha: float, t):
    """v_ref = p_hat' + alpha omega (cos omega t, sin omega t) = p_hat' + alpha dz/dt (in space, the third
    component p_hat_3' + alpha omega_3 cos omega_3 t)."""
    tau = omega * t
    aw = alpha * omega
    planar = (p_hat_dot[0] + aw * dmath.cos(tau), p_hat_dot[1] + aw * dmath.sin(tau))
    if len(p_hat_dot) == 2:
        return planar
    w3 = THIRD_AXIS_RATIO * omega
    return planar + (p_hat_dot[2] + alpha * w3 * dmath.cos(w3 * t),)


def capped(*v, max_speed):
    """v (n components) scaled down to |v| <= max_speed (unchanged for ``max_speed`` None)."""
    if max_speed is None:
        return v
    k = dmath.max(1.0, dmath.sqrt(total(c * c for c in v) + 1e-30) / max_speed)
    return tuple(c / k for c in v)
