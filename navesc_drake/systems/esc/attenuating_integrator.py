"""AttenuatingIntegrator: the paper's demodulation and integrator with an amplitude that the measurement
drives down at the source (``model.attenuation``), in the plane or in space (n = len(p_hat0)).

With z(omega t) the dither direction (``model.dither``) and alpha_max the paper's amplitude::

    nu     = (alpha_max / alpha) e                  (e itself if not ``scaled``)
    p_hat' = C z(omega t + phase) nu,  capped to |p_hat'| <= v_max
    s'     = omega_l (min(nu^2, s_cap) - s)
    alpha' = -lambda (alpha - min(alpha_max, alpha_min + kappa s))
    q_ref  = p_hat + alpha z(omega t),   v_ref = p_hat' + alpha dz/dt + alpha' z

The state (in the Context) is (p_hat (n), alpha, s), from (p_hat0, alpha_max, s_cap / 2).

Ports: input ``e`` (1); outputs ``p_hat`` (n, state only), ``reference`` (n, state and time),
``reference_velocity`` (n, feedthrough from e) and ``amplitude`` (1, alpha, state only).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from ...model.attenuation import amplitude_rate, capped_square, normalized_measurement, s_cap, s_start
from ...model.dither import dither, reference, reference_velocity
from .._scalar import basic_vector, set_vector, template_system
from ._centre import CentreIntegrator

__all__ = ["AttenuatingIntegrator", "AttenuatingIntegrator_"]


@template_system("AttenuatingIntegrator_")
def AttenuatingIntegrator_(T):
    class Impl(CentreIntegrator, LeafSystem_[T]):
        """p_hat' = C z nu, nu = (alpha_max / alpha) e; s' = omega_l (min(nu^2, s_cap) - s);
        alpha' = -lambda (alpha - min(alpha_max, alpha_min + kappa s)).

        Args:
            omega: dither frequency [rad/s].
            alpha_max: the paper's amplitude [m]: alpha(0) and the amplitude's cap.
            C: integrator gain (< 0 descends).
            alpha_min: the amplitude's floor [m].
            kappa: the amplitude's gain on s [m].
            rate: lambda, the amplitude's rate [1/s].
            lpf: omega_l, the low-pass filter's cut-off [rad/s].
            scaled: demodulate nu = (alpha_max / alpha) e (True) or e.
            p_hat0: p_hat(0), the start (n = its length, 2 or 3).
            max_speed: anti-windup cap on |p_hat'| [m/s] (None: no cap).
            phase, phase3: the demodulation's phases (0: the paper's).
        Ports:
            input ``e`` (1); outputs ``p_hat`` (n), ``reference`` (n), ``reference_velocity`` (n),
            ``amplitude`` (1).
        """

        def _construct(self, omega, alpha_max, C, alpha_min, kappa, rate, lpf, scaled=True, p_hat0=(0.0, 0.0),
                       max_speed=None, phase=0.0, phase3=0.0):
            self._args = (float(omega), float(alpha_max), float(C), float(alpha_min), float(kappa), float(rate),
                          float(lpf), bool(scaled))
            self._set_demodulation(omega, alpha_max, C, max_speed, phase, phase3)
            n = len(p_hat0)
            if n not in (2, 3):
                raise ValueError(f"AttenuatingIntegrator: p_hat0 has {n} components, expected 2 or 3")
            self._cap = s_cap(self._args[3], self._args[1], self._args[4])
            x0 = [float(v) for v in p_hat0] + [self._args[1], s_start(self._args[3], self._args[1], self._args[4])]
            self.DeclareContinuousState(basic_vector(T, x0))
            self._declare_centre(n)
            self.DeclareVectorOutputPort("amplitude", 1, self._calc_amplitude,
                                         prerequisites_of_calc={self.all_state_ticket()})

        @property
        def state_labels(self) -> list[str]:
            """Names of the state's components: p_hat_x, ..., alpha, s."""
            return self._p_hat_labels() + ["alpha", "s"]

        def state_at_source(self) -> list[float]:
            """(alpha, s) at the source's periodic orbit, to first order: (alpha_min, 0)."""
            return [self._args[3], 0.0]

        def _state(self, context):
            x = context.get_continuous_state_vector()
            n = self._n
            return [x.GetAtIndex(i) for i in range(n)], x.GetAtIndex(n), x.GetAtIndex(n + 1)

        def _nu(self, context, alpha):
            e = self.get_input_port(0).Eval(context)[0]
            return normalized_measurement(e, alpha, self._args[1], self._args[7])

        def _alpha_dot(self, alpha, s):
            _, alpha_max, _, alpha_min, kappa, rate, _, _ = self._args
            return amplitude_rate(alpha, s, alpha_min, alpha_max, kappa, rate)

        def DoCalcTimeDerivatives(self, context, derivatives):
            _, alpha, s = self._state(context)
            nu = self._nu(context, alpha)
            ds = self._args[6] * (capped_square(nu, self._cap) - s)
            set_vector(derivatives.get_mutable_vector(),
                       list(self._demodulated(context.get_time(), nu)) + [self._alpha_dot(alpha, s), ds])

        def _calc_amplitude(self, context, output):
            output.SetAtIndex(0, self._state(context)[1])

        def _calc_reference(self, context, output):
            p, alpha, _ = self._state(context)
            set_vector(output, reference(p, self._omega, alpha, context.get_time()))

        def _calc_reference_velocity(self, context, output):
            _, alpha, s = self._state(context)
            v = reference_velocity(self._demodulated(context.get_time(), self._nu(context, alpha)), self._omega,
                                   alpha, context.get_time())
            da = self._alpha_dot(alpha, s)
            z = dither(self._omega, context.get_time(), 0.0, self._n)
            set_vector(output, [vi + da * zi for vi, zi in zip(v, z)])

    return Impl


AttenuatingIntegrator = AttenuatingIntegrator_[None]
