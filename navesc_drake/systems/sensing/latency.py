"""Latency: a pure delay of N sample intervals, a shift register at the sample period T. For an input that
changes only at the sample times t_k = k T (a SampleHold's output, y[k] on t_k <= t < t_k+1),

    x_1[k+1] = y[k],   x_i[k+1] = x_i-1[k] (i = 2..N),   y_out[k] = x_N[k] = y[k - N],

so y_out(t) = y(t - N T) exactly (Drake's discrete updates at t_k all read the values before t_k). Before
the first N samples arrive x_i = ``initial``.

Ports: input ``y`` (1); output ``y_out`` (1, the last register, no feedthrough).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from .._scalar import basic_vector, template_system

__all__ = ["Latency", "Latency_"]


class ShiftRegister:
    """Mixin of the Latency and of the SampleHold (its one register): N registers x_i, all ``initial`` at the
    start, shifted every T (x_1+ = y, x_i+ = x_i-1); input ``y`` (1), output ``y_out`` = x_N (1, state only)."""

    def _declare_register(self, T, samples, period, initial):
        self._n, self._period = samples, period
        self._state = self.DeclareDiscreteState(basic_vector(T, [initial] * samples))
        self.DeclareVectorInputPort("y", 1)
        self.DeclareVectorOutputPort("y_out", 1, self._calc, prerequisites_of_calc={self.all_state_ticket()})
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)

    def _update(self, context, discrete_state):
        x = context.get_discrete_state(self._state)
        v = discrete_state.get_mutable_vector(0)
        v.SetAtIndex(0, self.get_input_port(0).Eval(context)[0])
        for i in range(1, self._n):
            v.SetAtIndex(i, x.GetAtIndex(i - 1))

    def _calc(self, context, output):
        output.SetAtIndex(0, context.get_discrete_state(self._state).GetAtIndex(self._n - 1))


@template_system("Latency_")
def Latency_(T):
    class Impl(ShiftRegister, LeafSystem_[T]):
        """x_1+ = y, x_i+ = x_i-1; y_out = x_N: y delayed by N T.

        Args:
            samples: N >= 1, the delay in sample intervals.
            period: T [s].
            initial: the registers before the first samples arrive.
        Ports:
            input ``y`` (1); output ``y_out`` (1).
        """

        def _construct(self, samples: int, period: float, initial: float = 0.0):
            if not (int(samples) >= 1 and period > 0.0):
                raise ValueError(f"Latency: need samples >= 1 and period > 0, got {samples}, {period}")
            self._declare_register(T, int(samples), float(period), float(initial))

        samples = property(lambda self: self._n)
        period = property(lambda self: self._period)
        delay = property(lambda self: self._n * self._period)

    return Impl


Latency = Latency_[None]
