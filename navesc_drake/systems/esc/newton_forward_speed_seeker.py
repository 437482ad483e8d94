"""NewtonForwardSpeedSeeker: the Newton version of the forward-speed seeker (Todorovski, Krstic 2025;
``model.unicycle_seeking``), its washout nu the HighPassFilter before it:

    v  = C d e sin(omega t) + a cos(omega t),   Omega = omega0,   e = J - nu,   nu' = h (J - nu),
    d' = omega_d d (1 - sgn(C) d (8 omega^2 / a^2) e cos(2 omega t)),   d(0) = d0,

a = alpha omega (C < 0 descends J; with F = -J and c = -C it is the paper's
d' = omega_d d (1 - d (8 omega^2 / a^2)(F - nu) cos 2 omega t)). Averaged, d -> 1 / H for the Hessian
J = (H / 2) |x - x*|^2, and the rate of the centre no longer depends on H. The state (in the Context) is d.
``p_hat`` is the logged dither centre, as the gradient seeker's (``ForwardSpeedSeeker``).

Ports: inputs ``e`` (1) and ``pose`` (3); outputs ``twist`` (2: v, Omega), ``p_hat`` (2) and ``d`` (1).
"""

from __future__ import annotations

import math

from pydrake.systems.framework import LeafSystem_

from ...model.unicycle_seeking import newton_d_rate
from .._scalar import basic_vector, set_vector, template_system
from .forward_speed_seeker import SeekerPorts

__all__ = ["NewtonForwardSpeedSeeker", "NewtonForwardSpeedSeeker_"]


@template_system("NewtonForwardSpeedSeeker_")
def NewtonForwardSpeedSeeker_(T):
    class Impl(SeekerPorts, LeafSystem_[T]):
        """v = C d e sin(omega t) + a cos(omega t), Omega = omega0,
        d' = omega_d d (1 - sgn(C) d (8 omega^2 / a^2) e cos 2 omega t).

        Args:
            omega, alpha, C, omega0, sensor_offset: as ForwardSpeedSeeker's.
            omega_d: the rate of the d filter [rad/s].
            d0: d(0), positive.
        Ports:
            inputs ``e`` (1), ``pose`` (3); outputs ``twist`` (2), ``p_hat`` (2), ``d`` (1).
        """

        def _construct(self, omega, alpha, C, omega0, omega_d, d0=1.0, sensor_offset=0.0):
            self._args = (float(omega), float(alpha), float(C), float(omega0), float(omega_d), float(d0))
            self._sensor_offset = float(sensor_offset)
            self.DeclareContinuousState(basic_vector(T, [self._args[5]]))
            self._declare_seeker(stateful=True)
            self.DeclareVectorOutputPort("d", 1, self._calc_d, prerequisites_of_calc={self.all_state_ticket()})

        omega = property(lambda self: self._args[0])
        alpha = property(lambda self: self._args[1])
        omega0 = property(lambda self: self._args[3])
        state_labels = property(lambda self: ["d"])

        def _d(self, context):
            return context.get_continuous_state_vector().GetAtIndex(0)

        def DoCalcTimeDerivatives(self, context, derivatives):
            omega, alpha, C, _, omega_d = self._args[:5]
            e = self.get_input_port(0).Eval(context)[0]
            rate = newton_d_rate(omega_d, self._d(context), e, alpha * omega, omega, context.get_time(),
                                 math.copysign(1.0, C))
            derivatives.get_mutable_vector().SetAtIndex(0, rate)

        def _calc_twist(self, context, output):
            set_vector(output, self._forward_twist(context, self._d(context)))

        def _calc_d(self, context, output):
            output.SetAtIndex(0, self._d(context))

    return Impl


NewtonForwardSpeedSeeker = NewtonForwardSpeedSeeker_[None]
