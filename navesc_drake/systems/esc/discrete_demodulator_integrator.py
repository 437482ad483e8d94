"""DiscreteDemodulatorIntegrator: the ESC integrator of the paper's robot runs, sampled at T_s = 2 pi / omega_s.

At each sample t_n = n T_s, with z(tau) = (sin tau, -cos tau):

    p_hat[n+1] = p_hat[n] + T_s C z(omega t_n) e[n]                               (forward-Euler integration)
    (with anti-windup, ``max_speed``: the increment capped at T_s v_max)
    v[n]       = (p_hat[n+1] + alpha z(omega t_{n+1}) - p_hat[n] - alpha z(omega t_n)) / T_s

v[n] is the velocity command held (zero-order hold) over [t_n, t_{n+1}): a velocity-actuated particle that
is at the probe reference r[n] = p_hat[n] + alpha z(omega t_n) at t_n reaches r[n+1] at t_{n+1}, so the
sensor reads at the reference at every sample. Between samples the reference is that particle's path,
r[n] + (t - t_n) v[n].

State: p_hat, v, r and t_n (the time of the last sample). Ports: input ``e`` (1); outputs ``p_hat`` (2),
``reference`` (2) and ``reference_velocity`` (2, the held command v).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from ...model.dither import capped, dither
from .._scalar import basic_vector, set_vector

__all__ = ["DiscreteDemodulatorIntegrator", "DiscreteDemodulatorIntegrator_"]


@TemplateSystem.define("DiscreteDemodulatorIntegrator_")
def DiscreteDemodulatorIntegrator_(T):
    class Impl(LeafSystem_[T]):
        """p_hat[n+1] = p_hat[n] + T_s C z(omega t_n) e[n]; the command is held between samples.

        Args:
            omega, alpha, C: as the DemodulatorIntegrator's.
            period: T_s = 2 pi / omega_s [s].
            p_hat0: p_hat(0).
            max_speed: anti-windup cap, the increment at most T_s max_speed (None: no cap).
            phase: the demodulation's phase, z(omega t_n + phase) e (0: the paper's loop).
        Ports:
            input ``e`` (1); outputs ``p_hat`` (2), ``reference`` (2), ``reference_velocity`` (2, held).
        """

        def _construct(self, omega, alpha, C, period, p_hat0=(0.0, 0.0), max_speed=None, phase=0.0, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._phase = float(phase)
            self._max_speed = None if max_speed is None else float(max_speed)
            self._omega, self._alpha, self._C = float(omega), float(alpha), float(C)
            self._period = float(period)
            self._p_hat0 = (float(p_hat0[0]), float(p_hat0[1]))
            # state: p_hat (2), held command v (2), reference at the last sample r (2), its time t_n (1)
            r0 = (self._p_hat0[0], self._p_hat0[1] - self._alpha)  # z(0) = (0, -1)
            self._state = self.DeclareDiscreteState(
                basic_vector(T, self._p_hat0 + (0.0, 0.0) + r0 + (0.0,))
            )
            self.DeclareVectorInputPort("e", 1)
            state = {self.all_state_ticket()}
            self.DeclareVectorOutputPort("p_hat", 2, self._calc_p_hat, prerequisites_of_calc=state)
            self.DeclareVectorOutputPort(
                "reference", 2, self._calc_reference, prerequisites_of_calc=state | {self.time_ticket()}
            )
            self.DeclareVectorOutputPort(
                "reference_velocity", 2, self._calc_velocity, prerequisites_of_calc=state
            )
            self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)

        def _construct_copy(self, other, converter=None):
            Impl._construct(
                self, other._omega, other._alpha, other._C, other._period, other._p_hat0, other._max_speed,
                other._phase, converter=converter,
            )

        omega = property(lambda self: self._omega)
        alpha = property(lambda self: self._alpha)
        C = property(lambda self: self._C)
        period = property(lambda self: self._period)

        def _update(self, context, discrete_state):
            x = context.get_discrete_state(self._state).CopyToVector()
            t = context.get_time()
            e = self.get_input_port(0).Eval(context)[0]
            zx, zy = dither(self._omega, t)
            dx, dy = (zx, zy) if self._phase == 0.0 else dither(self._omega, t, self._phase)
            # anti-windup (max_speed): the centre moves no faster than v_max
            ux, uy = capped(self._C * dx * e, self._C * dy * e, max_speed=self._max_speed)
            nx = x[0] + self._period * ux
            ny = x[1] + self._period * uy
            wx, wy = dither(self._omega, t + self._period)
            a = self._alpha
            rx, ry = x[0] + a * zx, x[1] + a * zy
            vx = (nx + a * wx - rx) / self._period
            vy = (ny + a * wy - ry) / self._period
            set_vector(discrete_state.get_mutable_vector(0), (nx, ny, vx, vy, rx, ry, t))

        def _calc_p_hat(self, context, output):
            x = context.get_discrete_state(self._state).CopyToVector()
            set_vector(output, (x[0], x[1]))

        def _calc_reference(self, context, output):
            x = context.get_discrete_state(self._state).CopyToVector()
            dt = context.get_time() - x[6]
            set_vector(output, (x[4] + dt * x[2], x[5] + dt * x[3]))

        def _calc_velocity(self, context, output):
            x = context.get_discrete_state(self._state).CopyToVector()
            set_vector(output, (x[2], x[3]))

    return Impl


DiscreteDemodulatorIntegrator = DiscreteDemodulatorIntegrator_[None]
