"""NewtonIntegrator: the Newton-based ESC's perturbation, demodulation, Riccati filter and integrator
(Ghaffari, Krstic, Nesic 2012), in the plane or in space (n = len(p_hat0)).

With the perturbation S(t) = (sin omega_1 t, -cos omega_2 t[, sin omega_3 t]), omega_i = r_i omega, and the
demodulations M(t), N(t) of ``model.newton`` (the paper's, each term divided by the high-pass filter's
response at its frequency)::

    G      = M(t) e                                       (gradient estimate, n)
    H^     = N(t) e                                       (Hessian estimate, symmetric n x n)
    Gamma' = omega_r Gamma - omega_r Gamma H^ Gamma       (Riccati filter; Gamma -> H^-1)
             (times sigma(y), plus (1 - sigma) omega_r (gamma0 I - Gamma): ``model.newton.newton_gate``,
              sigma = 1 for y <= phi_on, around the source)
    p_hat' = -K Gamma G,  capped to |p_hat'| <= v_max     (the Newton step)
    q_ref  = p_hat + alpha S(t),   v_ref = p_hat' + alpha S'(t)

The state (in the Context) is p_hat (n) then Gamma's upper triangle row by row (n (n + 1) / 2; the Riccati
flow keeps Gamma symmetric), Gamma(0) = gamma0 I. Averaged near the source, Gamma H = I and p_hat - p*
decays as e' = -K e, whatever the Hessian H.

Ports: inputs ``e`` (1, the high-passed measurement) and ``y`` (1, the measurement, for the gate); outputs ``p_hat`` (n, state only), ``reference`` (n,
state and time), ``reference_velocity`` (n, feedthrough from e) and ``gamma`` (n x n row by row, state only).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from ...model.dither import capped
from ...model.newton import (gamma_entries, gamma_matrix, newton_demodulation, newton_gate, newton_perturbation,
                             newton_perturbation_rate, symmetric_size)
from .._scalar import basic_vector, set_vector, template_system
from ._centre import CentreIntegrator

__all__ = ["NewtonIntegrator", "NewtonIntegrator_"]


@template_system("NewtonIntegrator_")
def NewtonIntegrator_(T):
    class Impl(CentreIntegrator, LeafSystem_[T]):
        """G = M e, H^ = N e, Gamma' = omega_r (Gamma - Gamma H^ Gamma), p_hat' = -K Gamma G.

        Args:
            omega: the base frequency [rad/s] (omega_i = r_i omega, ``model.newton.NEWTON_RATIOS``).
            alpha: perturbation amplitude a [m] on each axis.
            h: the high-pass filter's cut-off [rad/s] (the demodulation divides by its response).
            K: the Newton step's gain [1/s].
            omega_r: the Riccati filter's rate [rad/s].
            gamma0: Gamma(0) = gamma0 I.
            p_hat0: p_hat(0), the start (n = its length, 2 or 3).
            max_speed: cap on |p_hat'| [m/s] (None: no cap).
            phi_on, phi_off: the gate's thresholds on y (the paper's loop below phi_on).
        Ports:
            inputs ``e`` (1), ``y`` (1); outputs ``p_hat`` (n), ``reference`` (n), ``reference_velocity`` (n),
            ``gamma`` (n^2).
        """

        def _construct(self, omega, alpha, h, K, omega_r, gamma0, p_hat0=(0.0, 0.0), max_speed=None,
                       phi_on=0.1, phi_off=0.2):
            self._args = (float(omega), float(alpha), float(h), float(K), float(omega_r), float(gamma0))
            self._max_speed = None if max_speed is None else float(max_speed)
            self._gate = (float(phi_on), float(phi_off))
            n = len(p_hat0)
            if n not in (2, 3):
                raise ValueError(f"NewtonIntegrator: p_hat0 has {n} components, expected 2 or 3")
            eye = [[float(self._args[5]) if i == j else 0.0 for j in range(n)] for i in range(n)]
            self.DeclareContinuousState(basic_vector(T, [float(v) for v in p_hat0] + gamma_entries(eye, n)))
            self._declare_centre(n)
            self.DeclareVectorInputPort("y", 1)
            self.DeclareVectorOutputPort("gamma", n * n, self._calc_gamma,
                                         prerequisites_of_calc={self.all_state_ticket()})

        omega = property(lambda self: self._args[0])
        alpha = property(lambda self: self._args[1])
        K = property(lambda self: self._args[3])
        omega_r = property(lambda self: self._args[4])

        @property
        def state_labels(self) -> list[str]:
            """Names of the state's components: p_hat_x, ..., then gamma_xx, gamma_xy, ..."""
            axes = "xyz"[: self._n]
            return self._p_hat_labels() + [f"gamma_{a}{b}" for i, a in enumerate(axes) for b in axes[i:]]

        def _state(self, context):
            x = context.get_continuous_state_vector()
            n = self._n
            return self._p_hat(context), gamma_matrix([x.GetAtIndex(n + i) for i in range(symmetric_size(n))], n)

        def _step(self, context, M, e, Gam):
            """p_hat' = -K Gamma G, G = M e, capped."""
            n, K = self._n, self._args[3]
            G = [Mi * e for Mi in M]
            return capped(*(-K * sum(Gam[i][j] * G[j] for j in range(n)) for i in range(n)),
                          max_speed=self._max_speed)

        def _derivatives(self, context):
            """(p_hat', Gamma') at this time, state and inputs."""
            omega, alpha, h, K, omega_r, prior = self._args
            n = self._n
            e = self.get_input_port(0).Eval(context)[0]
            M, N = newton_demodulation(omega, alpha, h, context.get_time(), n)
            H = gamma_matrix([Ni * e for Ni in N], n)
            _, Gam = self._state(context)
            GH = [[sum(Gam[i][k] * H[k][j] for k in range(n)) for j in range(n)] for i in range(n)]
            GHG = [[sum(GH[i][k] * Gam[k][j] for k in range(n)) for j in range(n)] for i in range(n)]
            sigma = newton_gate(self.get_input_port(1).Eval(context)[0], *self._gate)
            riccati = [[omega_r * (sigma * (Gam[i][j] - GHG[i][j])
                                   + (1.0 - sigma) * ((prior if i == j else 0.0) - Gam[i][j]))
                        for j in range(n)] for i in range(n)]
            return self._step(context, M, e, Gam), gamma_entries(riccati, n)

        def DoCalcTimeDerivatives(self, context, derivatives):
            step, riccati = self._derivatives(context)
            set_vector(derivatives.get_mutable_vector(), list(step) + list(riccati))

        def _calc_reference(self, context, output):
            p, _ = self._state(context)
            S = newton_perturbation(self._args[0], context.get_time(), self._n)
            set_vector(output, [p[i] + self._args[1] * S[i] for i in range(self._n)])

        def _calc_reference_velocity(self, context, output):
            omega, alpha, h = self._args[:3]
            M, _ = newton_demodulation(omega, alpha, h, context.get_time(), self._n)
            step = self._step(context, M, self.get_input_port(0).Eval(context)[0], self._state(context)[1])
            dS = newton_perturbation_rate(self._args[0], context.get_time(), self._n)
            set_vector(output, [step[i] + self._args[1] * dS[i] for i in range(self._n)])

        def _calc_gamma(self, context, output):
            _, Gam = self._state(context)
            set_vector(output, [Gam[i][j] for i in range(self._n) for j in range(self._n)])

    return Impl


NewtonIntegrator = NewtonIntegrator_[None]
