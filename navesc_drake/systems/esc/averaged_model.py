"""AveragedModel: the averaged ESC dynamics of the paper's appendix (Eq. es_ode_av2), in real time t.

    p_av' = K [I + (h/omega) J] grad phi(p_av),   K = C alpha omega^2 / (2 (omega^2 + h^2)),   J = [[0, 1], [-1, 0]]

(the appendix writes it in tau = omega t, which divides the right-hand side by omega, and with -C, C > 0).
The gradient comes in on the ``grad_phi`` port, from the same SourceSensor and NavigationFunction systems as
the ESC loop uses (``add_averaged_model`` wires them), so there is one copy of phi in the project.

Linearised at the source p*, with grad^2 phi(p*) = beta(p*)^(-1/k) diag(2 q_x, 2 q_y):

    A = K [I + (h/omega) J] grad^2 phi(p*),   eigenvalues 2 K q beta(p*)^(-1/k) (1 +- i h/omega) for q_x = q_y = q.

The non-stalling loop (LogBarrier + NormalizedDemodulatorIntegrator, ``speed`` V given) averages to

    p_av' = K [I + (h/omega) J] g / sqrt(1 + C^2 s_av / (2 V^2)),
    s_av' = omega_l ((alpha |H|)^2 |g|^2 / 2 - s_av),      |H|^2 = omega^2 / (omega^2 + h^2),

with g = grad psi on the input port: s_av is the average of the integrator's low-passed e^2, and the
right-hand side is the paper's averaged field times a positive scalar.

In space (p_av0 of length 3) M = blockdiag(M_pair, K_3) (``model.averaging.averaged_matrix``); the
non-stalling loop's model is planar.

Ports: input ``grad_phi`` (n; grad psi for the non-stalling loop); output ``p_av`` (n, state only).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from ...model.averaging import averaged_gain, averaged_matrix, default_s0, mean_square_of_e, speed_gain
from .._scalar import basic_vector, set_vector, template_system

__all__ = ["AveragedModel", "AveragedModel_"]


@template_system("AveragedModel_")
def AveragedModel_(T):
    class Impl(LeafSystem_[T]):
        """p_av' = K [I + (h/omega) J] grad phi(p_av), K = C alpha omega^2 / (2 (omega^2 + h^2)).

        Args:
            omega, alpha, C, h: the loop's dither frequency [rad/s], amplitude [m], gain and filter cut-off.
            p_av0: p_av(0).
            speed: V [m/s] for the normalized loop's averaged model (state p_av, s_av); None: the paper's.
            speed_filter: omega_l [rad/s] of the normalized loop.
            s0: s_av(0) (default: the integrator's prior).
            phase: the loop's demodulation phase: M = (C alpha |H| / 2) R(phase - atan(h/omega))
                (``model.averaging.averaged_matrix``; the paper's phase 0 gives K [I + (h/omega) J]).
        Ports:
            input ``grad_phi`` (n); output ``p_av`` (n), n = len(p_av0).
        """

        def _construct(self, omega, alpha, C, h, p_av0=(0.0, 0.0), speed=None, speed_filter=4.0, s0=None,
                       phase=0.0, phase3=0.0):
            self._args = (float(omega), float(alpha), float(C), float(h))
            p_av0 = tuple(float(v) for v in p_av0)
            n = self._n = len(p_av0)
            if n != 2 and speed is not None:
                raise ValueError("the non-stalling loop's averaged model is planar")
            self._M = averaged_matrix(*self._args, float(phase), n, float(phase3))
            self._speed = None if speed is None else float(speed)
            self._omega_l = float(speed_filter)
            s0 = default_s0(float(alpha)) if s0 is None else float(s0)
            self.DeclareContinuousState(basic_vector(T, p_av0 if self._speed is None else p_av0 + (s0,)))
            self.DeclareVectorInputPort("grad_phi", n)
            self.DeclareVectorOutputPort(
                "p_av", n, self._calc_p_av, prerequisites_of_calc={self.all_state_ticket()}
            )

        @property
        def gain(self) -> float:
            return averaged_gain(*self._args)

        def DoCalcTimeDerivatives(self, context, derivatives):
            g = self.get_input_port(0).Eval(context)
            M = self._M
            v = (M[0, 0] * g[0] + M[0, 1] * g[1], M[1, 0] * g[0] + M[1, 1] * g[1])
            if len(g) == 3:
                v = v + (M[2, 2] * g[2],)
            if self._speed is None:
                set_vector(derivatives.get_mutable_vector(), v)
                return
            omega, alpha, C, h = self._args
            s = context.get_continuous_state_vector().GetAtIndex(2)
            gain = speed_gain(C, self._speed, s)
            mean_square = mean_square_of_e(omega, alpha, h, g[0], g[1])
            set_vector(derivatives.get_mutable_vector(), (gain * v[0], gain * v[1], self._omega_l * (mean_square - s)))

        def _calc_p_av(self, context, output):
            x = context.get_continuous_state_vector()
            set_vector(output, [x.GetAtIndex(i) for i in range(self._n)])

    return Impl


AveragedModel = AveragedModel_[None]
