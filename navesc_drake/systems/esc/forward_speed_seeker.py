"""ForwardSpeedSeeker: the unicycle source seeker with a tuned forward speed and a constant turn rate
(Zhang, Arnold, Ghods, Siranosian, Krstic 2007; ``model.unicycle_seeking``), its washout nu the
HighPassFilter before it:

    v = C e sin(omega t) + a cos(omega t),   Omega = omega0,   e = J - nu,   nu' = h (J - nu),

a = alpha omega (the dither's speed amplitude; C < 0 descends J). It has no state of its own and reads no
position: ``p_hat`` (the centre of the dither, p_hat = q - (a rho / omega) (sin(omega t) e_theta +
(omega0 / omega) cos(omega t) e_theta_perp), rho = omega^2 / (omega^2 - omega0^2), q the sensor: the
lag-free turning dither taken out) is a logged estimate only, from the plant's pose.

Ports: inputs ``e`` (1) and ``pose`` (3: the axle's x, y, theta); outputs ``twist`` (2: v, Omega; time and
e) and ``p_hat`` (2: time and pose).
"""

from __future__ import annotations

import pydrake.math as dmath
from pydrake.systems.framework import LeafSystem_

from ...model.unicycle_seeking import dither_displacement, forward_speed
from .._scalar import set_vector, template_system

__all__ = ["ForwardSpeedSeeker", "ForwardSpeedSeeker_", "dither_centre"]


def dither_centre(pose, a, omega, t, sensor_offset, omega0):
    """The sensor's point less the turning dither's displacement (``model.unicycle_seeking``)."""
    along, across = dither_displacement(a, omega, t, omega0)
    along, across = sensor_offset - along, -across
    c, s = dmath.cos(pose[2]), dmath.sin(pose[2])
    return pose[0] + along * c - across * s, pose[1] + along * s + across * c


class SeekerPorts:
    """Mixin of the unicycle seekers: inputs ``e`` (1) and ``pose`` (3); outputs ``twist`` (2: time, e and the
    state if ``stateful``) and ``p_hat`` (2: time and pose), by the class's ``_calc_twist`` and ``_calc_p_hat``
    (by default the forward-speed seekers' dither centre: ``self._args`` begins omega, alpha, C, omega0)."""

    def _declare_seeker(self, stateful=False):
        e = self.DeclareVectorInputPort("e", 1)
        pose = self.DeclareVectorInputPort("pose", 3)
        twist = {self.time_ticket(), e.ticket()} | ({self.all_state_ticket()} if stateful else set())
        self.DeclareVectorOutputPort("twist", 2, self._calc_twist, prerequisites_of_calc=twist)
        self.DeclareVectorOutputPort("p_hat", 2, self._calc_p_hat,
                                     prerequisites_of_calc={self.time_ticket(), pose.ticket()})

    def _forward_twist(self, context, d):
        """(v, Omega) = (C d e sin(omega t) + a cos(omega t), omega0) of the forward-speed seekers."""
        omega, alpha, C, omega0 = self._args[:4]
        e = self.get_input_port(0).Eval(context)[0]
        return forward_speed(C, d, e, alpha * omega, omega, context.get_time()), omega0

    def _calc_p_hat(self, context, output):
        omega, alpha, _, omega0 = self._args[:4]
        set_vector(output, dither_centre(self.get_input_port(1).Eval(context), alpha * omega, omega,
                                         context.get_time(), self._sensor_offset, omega0))


@template_system("ForwardSpeedSeeker_")
def ForwardSpeedSeeker_(T):
    class Impl(SeekerPorts, LeafSystem_[T]):
        """v = C e sin(omega t) + alpha omega cos(omega t), Omega = omega0.

        Args:
            omega: the dither frequency [rad/s].
            alpha: the dither's displacement amplitude [m] (a = alpha omega).
            C: the gain (C < 0 descends).
            omega0: the constant turn rate [rad/s].
            sensor_offset: the sensor ahead of the axle [m] (for ``p_hat`` only).
        Ports:
            inputs ``e`` (1), ``pose`` (3); outputs ``twist`` (2), ``p_hat`` (2).
        """

        def _construct(self, omega, alpha, C, omega0, sensor_offset=0.0):
            self._args = (float(omega), float(alpha), float(C), float(omega0))
            self._sensor_offset = float(sensor_offset)
            self._declare_seeker()

        omega = property(lambda self: self._args[0])
        alpha = property(lambda self: self._args[1])
        omega0 = property(lambda self: self._args[3])

        def _calc_twist(self, context, output):
            set_vector(output, self._forward_twist(context, 1.0))

    return Impl


ForwardSpeedSeeker = ForwardSpeedSeeker_[None]
