"""What the ESC integrators share: the ports of the centre p_hat and its probe reference, and the
demodulation with its anti-windup.

    p_hat' = C z(omega t + phase) e,  capped to |p_hat'| <= v_max        (``model.dither``)

Ports: input ``e`` (1); outputs ``p_hat`` (n, state only: the state's first n components), ``reference`` (n,
state and time) and ``reference_velocity`` (n, feedthrough from e; a sampled integrator's held command reads
the state only).
"""

from __future__ import annotations

from ...model.dither import capped, dither, reference, reference_velocity
from .._scalar import set_vector

__all__ = ["CentreIntegrator"]


class CentreIntegrator:
    """Mixin of a LeafSystem_[T] integrating the ESC centre p_hat (n = ``self._n``).

    ``_set_demodulation`` keeps the parameters, ``_declare_centre`` declares the shared ports; by default
    q_ref = p_hat + alpha z(omega t) and v_ref = p_hat' + alpha dz/dt (p_hat' the class's ``_p_hat_dot``).

    The host class provides ``_p_hat_dot(context)`` (p_hat' as n scalars) and calls ``_declare_centre``; it
    calls ``_set_demodulation`` unless it overrides ``omega``, ``alpha``, the reference outputs and
    ``_demodulated`` (the Newton integrator, whose gain is its Hessian estimate: it has no ``C``). A host whose
    p_hat is not the continuous state's first n components (a sampled integrator) overrides ``_p_hat``.
    """

    omega = property(lambda self: self._omega)
    alpha = property(lambda self: self._alpha)
    C = property(lambda self: self._C)

    def _set_demodulation(self, omega, alpha, C, max_speed=None, phase=0.0, phase3=0.0):
        """omega, alpha, C, the anti-windup cap (None: none) and the demodulation's phases."""
        self._omega, self._alpha, self._C = float(omega), float(alpha), float(C)
        self._max_speed = None if max_speed is None else float(max_speed)
        self._phase, self._phase3 = float(phase), float(phase3)

    def _declare_centre(self, n, feedthrough=True):
        """Input ``e`` (1); outputs ``p_hat``, ``reference``, ``reference_velocity`` (n each)."""
        self._n = n
        e = self.DeclareVectorInputPort("e", 1)
        state = {self.all_state_ticket()}
        self.DeclareVectorOutputPort("p_hat", n, self._calc_p_hat, prerequisites_of_calc=state)
        self.DeclareVectorOutputPort("reference", n, self._calc_reference,
                                     prerequisites_of_calc=state | {self.time_ticket()})
        velocity = state | {self.time_ticket(), e.ticket()} if feedthrough else state
        self.DeclareVectorOutputPort("reference_velocity", n, self._calc_reference_velocity,
                                     prerequisites_of_calc=velocity)

    def _p_hat(self, context):
        """p_hat, the continuous state's first n components."""
        x = context.get_continuous_state_vector()
        return [x.GetAtIndex(i) for i in range(self._n)]

    def _p_hat_labels(self):
        """Names of p_hat's components in the state: p_hat_x, p_hat_y(, p_hat_z)."""
        return [f"p_hat_{axis}" for axis in "xyz"[: self._n]]

    def _calc_p_hat(self, context, output):
        set_vector(output, self._p_hat(context))

    def _calc_reference(self, context, output):
        set_vector(output, reference(self._p_hat(context), self._omega, self._alpha, context.get_time()))

    def _calc_reference_velocity(self, context, output):
        v = self._p_hat_dot(context)
        set_vector(output, reference_velocity(v, self._omega, self._alpha, context.get_time()))

    def _demodulated(self, t, signal):
        """C z(omega t + phase) signal, capped to |.| <= max_speed (the anti-windup; None: no cap)."""
        z = dither(self._omega, t, self._phase, self._n, self._phase3)
        return capped(*(self._C * zi * signal for zi in z), max_speed=self._max_speed)
