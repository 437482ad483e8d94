"""DemodulatorIntegrator: the dither, the demodulation and the integrator of the ESC loop, in the plane or
in space (n = len(p_hat0); in space the third axis is dithered at omega_3, ``model.dither``).

With the dither phase tau = omega t and dither direction z(tau) = (sin tau, -cos tau):

    p_hat' = C z(omega t) e                              (demodulate by z, integrate into the ESC centre)
    q_ref  = p_hat + alpha z(omega t)                    (the probe reference)
    v_ref  = p_hat' + alpha omega (cos omega t, sin omega t)   (its velocity, d q_ref / dt)

C < 0 descends (the paper's experiments use C = -10, -200, -20; its appendix writes the loop with -C, C > 0).
Anti-windup (``max_speed``, for a robot that cannot follow a fast centre): p_hat' = C z e / max(1, |C z e| / v_max).

Ports: input ``e`` (1, the high-passed measurement); outputs ``p_hat`` (n, state only), ``reference`` (n,
state and time) and ``reference_velocity`` (n, feedthrough from e).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from .._scalar import basic_vector, set_vector, template_system
from ._centre import CentreIntegrator

__all__ = ["DemodulatorIntegrator", "DemodulatorIntegrator_"]


@template_system("DemodulatorIntegrator_")
def DemodulatorIntegrator_(T):
    class Impl(CentreIntegrator, LeafSystem_[T]):
        """p_hat' = C z(omega t) e; outputs p_hat, q_ref = p_hat + alpha z and v_ref = d q_ref / dt.

        Args:
            omega: dither frequency [rad/s].
            alpha: dither amplitude [m].
            C: integrator gain (< 0 descends).
            p_hat0: p_hat(0), the start.
            max_speed: anti-windup cap on |p_hat'| [m/s] (None: no cap).
            phase: the demodulation's phase: p_hat' = C z(omega t + phase) e (0: the paper's loop).
            phase3: in space, the third axis's demodulation phase (at omega_3).
        Ports:
            input ``e`` (1); outputs ``p_hat`` (n), ``reference`` (n), ``reference_velocity`` (n).
        """

        def _construct(self, omega, alpha, C, p_hat0=(0.0, 0.0), max_speed=None, phase=0.0, phase3=0.0):
            self._set_demodulation(omega, alpha, C, max_speed, phase, phase3)
            p_hat0 = tuple(float(v) for v in p_hat0)
            self.DeclareContinuousState(basic_vector(T, p_hat0))
            self._declare_centre(len(p_hat0))

        def _p_hat_dot(self, context):
            return self._demodulated(context.get_time(), self.get_input_port(0).Eval(context)[0])

        def DoCalcTimeDerivatives(self, context, derivatives):
            set_vector(derivatives.get_mutable_vector(), self._p_hat_dot(context))

    return Impl


DemodulatorIntegrator = DemodulatorIntegrator_[None]
