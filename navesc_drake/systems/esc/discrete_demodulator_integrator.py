"""DiscreteDemodulatorIntegrator: the ESC integrator of the paper's robot runs, sampled at T_s = 2 pi / omega_s.

At each sample t_n = n T_s, with z(tau) = (sin tau, -cos tau) in the plane (in space the third axis at
omega_3, ``model.dither``; n = len(p_hat0)):

    p_hat[n+1] = p_hat[n] + T_s C z(omega t_n) e[n]                               (forward-Euler integration)
    (with anti-windup, ``max_speed``: the increment capped at T_s v_max)
    v[n]       = (p_hat[n+1] + alpha z(omega t_{n+1}) - p_hat[n] - alpha z(omega t_n)) / T_s

v[n] is the velocity command held (zero-order hold) over [t_n, t_{n+1}): a velocity-actuated particle that
is at the probe reference r[n] = p_hat[n] + alpha z(omega t_n) at t_n reaches r[n+1] at t_{n+1}, so the
sensor reads at the reference at every sample. Between samples the reference is that particle's path,
r[n] + (t - t_n) v[n].

State: p_hat, v, r (n each) and t_n (the time of the last sample). Ports: input ``e`` (1); outputs
``p_hat`` (n), ``reference`` (n) and ``reference_velocity`` (n, the held command v).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from ...model.dither import dither
from .._scalar import basic_vector, set_vector, template_system
from ._centre import CentreIntegrator

__all__ = ["DiscreteDemodulatorIntegrator", "DiscreteDemodulatorIntegrator_"]


@template_system("DiscreteDemodulatorIntegrator_")
def DiscreteDemodulatorIntegrator_(T):
    class Impl(CentreIntegrator, LeafSystem_[T]):
        """p_hat[n+1] = p_hat[n] + T_s C z(omega t_n) e[n]; the command is held between samples.

        Args:
            omega, alpha, C: as the DemodulatorIntegrator's.
            period: T_s = 2 pi / omega_s [s].
            p_hat0: p_hat(0).
            max_speed: anti-windup cap, the increment at most T_s max_speed (None: no cap).
            phase: the demodulation's phase, z(omega t_n + phase) e (0: the paper's loop).
            phase3: in space, the third axis's demodulation phase (at omega_3).
        Ports:
            input ``e`` (1); outputs ``p_hat`` (n), ``reference`` (n), ``reference_velocity`` (n, held).
        """

        def _construct(self, omega, alpha, C, period, p_hat0=(0.0, 0.0), max_speed=None, phase=0.0, phase3=0.0):
            self._set_demodulation(omega, alpha, C, max_speed, phase, phase3)
            self._period = float(period)
            p_hat0 = tuple(float(v) for v in p_hat0)
            n = len(p_hat0)
            # state: p_hat (n), held command v (n), reference at the last sample r (n), its time t_n (1)
            z0 = dither(self._omega, 0.0, n=n)
            r0 = tuple(p + self._alpha * float(z) for p, z in zip(p_hat0, z0))
            self._state = self.DeclareDiscreteState(basic_vector(T, p_hat0 + (0.0,) * n + r0 + (0.0,)))
            self._declare_centre(n, feedthrough=False)
            self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)

        period = property(lambda self: self._period)

        def _update(self, context, discrete_state):
            x = context.get_discrete_state(self._state).CopyToVector()
            t = context.get_time()
            e = self.get_input_port(0).Eval(context)[0]
            n, Ts, a = self._n, self._period, self._alpha
            z = dither(self._omega, t, n=n)
            u = self._demodulated(t, e)  # anti-windup (max_speed): the centre moves no faster than v_max
            w = dither(self._omega, t + Ts, n=n)
            new = [x[i] + Ts * u[i] for i in range(n)]
            r = [x[i] + a * z[i] for i in range(n)]
            v = [(new[i] + a * w[i] - r[i]) / Ts for i in range(n)]
            set_vector(discrete_state.get_mutable_vector(0), (*new, *v, *r, t))

        def _p_hat(self, context):
            return tuple(context.get_discrete_state(self._state).CopyToVector()[: self._n])

        def _calc_reference(self, context, output):
            x = context.get_discrete_state(self._state).CopyToVector()
            n = self._n
            dt = context.get_time() - x[3 * n]
            set_vector(output, tuple(x[2 * n + i] + dt * x[n + i] for i in range(n)))

        def _calc_reference_velocity(self, context, output):
            x = context.get_discrete_state(self._state).CopyToVector()
            set_vector(output, tuple(x[self._n : 2 * self._n]))

    return Impl


DiscreteDemodulatorIntegrator = DiscreteDemodulatorIntegrator_[None]
