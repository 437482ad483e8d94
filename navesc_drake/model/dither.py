"""The dither of the 2-D ESC loop and what the three integrators build from it, scalar-generic.

With the dither phase tau = omega t:

    z(tau)       = (sin tau, -cos tau)                    the dither direction
    q_ref        = p_hat + alpha z(omega t)               the probe reference
    v_ref        = p_hat' + alpha omega (cos tau, sin tau)  its velocity d q_ref / dt

the demodulation direction z(omega t + phase) (phase 0 in the paper; atan(h/omega) for the
phase-compensated loop, which cancels the high-pass filter's lead), and the anti-windup cap of the centre's speed, v -> v / max(1, |v| / v_max), for a robot that cannot follow
a fast centre (v_max None: no cap).
"""

from __future__ import annotations

import pydrake.math as dmath

__all__ = ["capped", "dither", "reference", "reference_velocity"]


def dither(omega: float, t, phase: float = 0.0):
    """z(omega t + phase) = (sin(omega t + phase), -cos(omega t + phase))."""
    tau = omega * t if phase == 0.0 else omega * t + phase
    return dmath.sin(tau), -dmath.cos(tau)


def reference(p_hat, omega: float, alpha: float, t):
    """q_ref = p_hat + alpha z(omega t)."""
    tau = omega * t
    return p_hat[0] + alpha * dmath.sin(tau), p_hat[1] - alpha * dmath.cos(tau)


def reference_velocity(p_hat_dot, omega: float, alpha: float, t):
    """v_ref = p_hat' + alpha omega (cos omega t, sin omega t) = p_hat' + alpha dz/dt."""
    tau = omega * t
    aw = alpha * omega
    return p_hat_dot[0] + aw * dmath.cos(tau), p_hat_dot[1] + aw * dmath.sin(tau)


def capped(vx, vy, max_speed):
    """(vx, vy) scaled down to |v| <= max_speed (unchanged for ``max_speed`` None)."""
    if max_speed is None:
        return vx, vy
    k = dmath.max(1.0, dmath.sqrt(vx * vx + vy * vy + 1e-30) / max_speed)
    return vx / k, vy / k
