"""Dropout: each sample of a held measurement is lost with probability p, and the last value that arrived
is held in its place. On the sample interval k (t_k <= t < t_k+1, t_k = k T, the input changing only at the
t_k: a SampleHold's output),

    y_out = h[k] + kept[k] (y - h[k]),      h[k+1] = y_out[k],      s[k+1] = (A s[k] + B) mod M,

kept[k] = floor(s[k+1] / M - p + 1) in {0, 1} (``model.sensor_models``: a linear congruential generator on
exact integers, s[0] from the seed; the update at t_k both stores h and steps the generator, so interval k
reads the draw of s[k+1]). The state (h, s) is discrete and lives in the Context: the same seed gives the
same losses, on every path. Before the first sample h = ``initial``.

Ports: input ``y`` (1); output ``y_out`` (1, direct feedthrough of y on the kept intervals).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from ...model.sensor_models import dropout_kept, dropout_next, dropout_state
from .._scalar import basic_vector, template_system

__all__ = ["Dropout", "Dropout_"]


@template_system("Dropout_")
def Dropout_(T):
    class Impl(LeafSystem_[T]):
        """y_out = h + kept(s) (y - h); h+ = y_out, s+ = (A s + B) mod M.

        Args:
            probability: p, the chance that a sample is lost (0 <= p < 1).
            period: T [s], the interval of the input's samples.
            seed: the generator's seed.
            initial: h before the first sample.
        Ports:
            input ``y`` (1); output ``y_out`` (1).
        """

        def _construct(self, probability: float, period: float, seed: int = 0, initial: float = 0.0):
            if not (0.0 <= probability < 1.0 and period > 0.0):
                raise ValueError(f"Dropout: need 0 <= probability < 1 and period > 0, got {probability}, {period}")
            self._p, self._period = float(probability), float(period)
            self._state = self.DeclareDiscreteState(basic_vector(T, [float(initial), dropout_state(int(seed))]))
            y = self.DeclareVectorInputPort("y", 1)
            self.DeclareVectorOutputPort("y_out", 1, self._calc,
                                         prerequisites_of_calc={y.ticket(), self.all_state_ticket()})
            self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)

        probability = property(lambda self: self._p)
        period = property(lambda self: self._period)

        def _out(self, context):
            x = context.get_discrete_state(self._state)
            h, s = x.GetAtIndex(0), x.GetAtIndex(1)
            return h + dropout_kept(s, self._p) * (self.get_input_port(0).Eval(context)[0] - h), s

        def _update(self, context, discrete_state):
            y, s = self._out(context)
            v = discrete_state.get_mutable_vector(0)
            v.SetAtIndex(0, y)
            v.SetAtIndex(1, dropout_next(s))

        def _calc(self, context, output):
            output.SetAtIndex(0, self._out(context)[0])

    return Impl


Dropout = Dropout_[None]
