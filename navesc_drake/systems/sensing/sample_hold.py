"""SampleHold: the measurement sampled every T seconds and held in between (a zero-order hold),

    x[k] = y(t_k),  t_k = k T,        y_out(t) = x[k]  for t_k <= t < t_k+1,

x a discrete state updated at t_k (Drake's periodic update, at t = 0 too); before the first sample
x = ``initial`` (the noise-free measurement at the start).

Ports: input ``y`` (1); output ``y_out`` (1, the held state, no feedthrough).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .._scalar import basic_vector

__all__ = ["SampleHold", "SampleHold_"]


@TemplateSystem.define("SampleHold_")
def SampleHold_(T):
    class Impl(LeafSystem_[T]):
        """x[k] = y(k T); y_out = x.

        Args:
            period: T [s] (> 0).
            initial: x before the first sample.
        Ports:
            input ``y`` (1); output ``y_out`` (1).
        """

        def _construct(self, period: float, initial: float = 0.0, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not period > 0.0:
                raise ValueError(f"SampleHold: period must be positive, got {period}")
            self._period = float(period)
            self._initial = float(initial)
            self._state = self.DeclareDiscreteState(basic_vector(T, [self._initial]))
            self.DeclareVectorInputPort("y", 1)
            self.DeclareVectorOutputPort("y_out", 1, self._calc, prerequisites_of_calc={self.all_state_ticket()})
            self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._period, other._initial, converter=converter)

        period = property(lambda self: self._period)

        def _update(self, context, discrete_state):
            discrete_state.get_mutable_vector(0).SetAtIndex(0, self.get_input_port(0).Eval(context)[0])

        def _calc(self, context, output):
            output.SetAtIndex(0, context.get_discrete_state(self._state).GetAtIndex(0))

    return Impl


SampleHold = SampleHold_[None]
