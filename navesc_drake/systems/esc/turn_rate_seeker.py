"""TurnRateSeeker: the unicycle source seeker with a constant forward speed and a tuned turn rate (Cochran,
Krstic 2009; ``model.unicycle_seeking``), its washout the HighPassFilter before it:

    v = V,   Omega = a omega cos(omega t) + C xi sin(omega t),   xi = J - nu,   nu' = h (J - nu),

a [rad] the heading dither's amplitude (C < 0 descends J). Averaged, the unicycle circles the source on a
ring (``model.unicycle_seeking.angular_ring_radius``). It has no state of its own and reads no position:
``p_hat``, the axle's mean (the axle less its lag-free dither across the heading, -(V a / omega)
cos(omega t) n, n the left normal), is a logged estimate only, from the plant's pose.

Ports: inputs ``e`` (1: xi) and ``pose`` (3); outputs ``twist`` (2: V, Omega) and ``p_hat`` (2).
"""

from __future__ import annotations

import pydrake.math as dmath
from pydrake.systems.framework import LeafSystem_

from ...model.unicycle_seeking import heading_dither_offset, turn_rate
from .._scalar import set_vector, template_system
from .forward_speed_seeker import SeekerPorts

__all__ = ["TurnRateSeeker", "TurnRateSeeker_"]


@template_system("TurnRateSeeker_")
def TurnRateSeeker_(T):
    class Impl(SeekerPorts, LeafSystem_[T]):
        """v = V, Omega = a omega cos(omega t) + C xi sin(omega t).

        Args:
            omega: the dither frequency [rad/s].
            amplitude: a, the heading dither's amplitude [rad].
            C: the gain (C < 0 descends).
            speed: V, the constant forward speed [m/s].
        Ports:
            inputs ``e`` (1), ``pose`` (3); outputs ``twist`` (2), ``p_hat`` (2).
        """

        def _construct(self, omega, amplitude, C, speed):
            self._args = (float(omega), float(amplitude), float(C), float(speed))
            self._declare_seeker()

        omega = property(lambda self: self._args[0])

        def _calc_twist(self, context, output):
            omega, amplitude, C, speed = self._args
            e = self.get_input_port(0).Eval(context)[0]
            set_vector(output, (speed, turn_rate(C, e, amplitude, omega, context.get_time())))

        def _calc_p_hat(self, context, output):
            omega, amplitude, _, speed = self._args
            pose = self.get_input_port(1).Eval(context)
            across = -heading_dither_offset(speed, amplitude, omega, context.get_time())
            set_vector(output, (pose[0] - across * dmath.sin(pose[2]), pose[1] + across * dmath.cos(pose[2])))

    return Impl


TurnRateSeeker = TurnRateSeeker_[None]
