"""NormalizedDemodulatorIntegrator: the ESC integrator with its speed normalised by the measured gradient size.

With tau = omega t, z(tau) = (sin tau, -cos tau) and the high-passed measurement e:

    p_hat' = C z(omega t) e / sqrt(1 + C^2 s / (2 V^2))      (demodulate, normalise, integrate)
    s'     = omega_l (e^2 - s)                                (low-passed mean square of e)
    q_ref  = p_hat + alpha z(omega t),   v_ref = p_hat' + alpha omega (cos omega t, sin omega t)

Why s measures the speed. For the dither, e ~ alpha |H| grad psi . z(tau - theta) with |H| the filter's
gain at omega, so the mean of e^2 is (alpha |H|)^2 |grad psi|^2 / 2, and C^2 s / 2 estimates
|K [I + (h/omega) J] grad psi|^2 = (C alpha |H| / 2)^2 |grad psi|^2, the squared speed of the paper's averaged
loop (|z| = 1, so |z e|^2 = e^2 and s needs no demodulation). The averaged centre therefore moves at

    p_av' = K [I + (h/omega) J] grad psi / sqrt(1 + |K [I + (h/omega) J] grad psi|^2 / V^2):

the paper's averaged vector field times a positive scalar (its direction unchanged, the skew term
included), at the paper's speed where that is below V and at about V where it is above. s(0) is a
deliberately large prior (``s0``, default (50 alpha)^2 / 2: a gradient of 50), so the start is slow and
s decays onto the measured value within a few 1 / omega_l instead of growing onto it from below.

``omega_l`` must sit well below 2 omega (e^2 ripples at 2 omega; our default 4 rad/s attenuates that
ripple twentyfold for omega = 40).

Ports: input ``e`` (1); outputs ``p_hat`` (2), ``reference`` (2), ``reference_velocity`` (2) as the
DemodulatorIntegrator's, and ``speed_gain`` (1): the factor 1 / sqrt(1 + C^2 s / (2 V^2)).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from ...model.averaging import default_s0, speed_gain
from ...model.dither import dither
from .._scalar import basic_vector, set_vector, template_system
from ._centre import CentreIntegrator

__all__ = ["NormalizedDemodulatorIntegrator", "NormalizedDemodulatorIntegrator_"]


@template_system("NormalizedDemodulatorIntegrator_")
def NormalizedDemodulatorIntegrator_(T):
    class Impl(CentreIntegrator, LeafSystem_[T]):
        """p_hat' = C z e / sqrt(1 + C^2 s / (2 V^2)),  s' = omega_l (e^2 - s).

        Args:
            omega, alpha, C: as the DemodulatorIntegrator's.
            speed: V [m/s], the averaged speed cap.
            speed_filter: omega_l [rad/s], the low-pass of e^2.
            p_hat0: p_hat(0).
            s0: s(0) (default: the prior of a gradient of 50).
            phase: the demodulation's phase (0: the paper's).
        Ports:
            input ``e`` (1); outputs ``p_hat``, ``reference``, ``reference_velocity`` (2 each), ``speed_gain`` (1).
        """

        def _construct(self, omega, alpha, C, speed, speed_filter=4.0, p_hat0=(0.0, 0.0), s0=None, phase=0.0):
            if not speed > 0 or not speed_filter > 0:
                raise ValueError("NormalizedDemodulatorIntegrator: speed and speed_filter must be positive")
            self._set_demodulation(omega, alpha, C, phase=phase)
            self._V = float(speed)
            self._omega_l = float(speed_filter)
            s0 = default_s0(self._alpha) if s0 is None else float(s0)
            self.DeclareContinuousState(basic_vector(T, (float(p_hat0[0]), float(p_hat0[1]), s0)))
            self._declare_centre(2)
            self.DeclareVectorOutputPort("speed_gain", 1, self._calc_gain,
                                         prerequisites_of_calc={self.all_state_ticket()})

        speed = property(lambda self: self._V)
        speed_filter = property(lambda self: self._omega_l)

        def _gain(self, context):
            return speed_gain(self._C, self._V, context.get_continuous_state_vector().GetAtIndex(2))

        def _p_hat_dot(self, context):
            zx, zy = dither(self._omega, context.get_time(), self._phase)
            g = self._C * self.get_input_port(0).Eval(context)[0] * self._gain(context)
            return g * zx, g * zy

        def DoCalcTimeDerivatives(self, context, derivatives):
            e = self.get_input_port(0).Eval(context)[0]
            s = context.get_continuous_state_vector().GetAtIndex(2)
            vx, vy = self._p_hat_dot(context)
            set_vector(derivatives.get_mutable_vector(), (vx, vy, self._omega_l * (e * e - s)))

        def _calc_gain(self, context, output):
            output.SetAtIndex(0, self._gain(context))

    return Impl


NormalizedDemodulatorIntegrator = NormalizedDemodulatorIntegrator_[None]
