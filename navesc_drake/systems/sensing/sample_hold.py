"""SampleHold: the measurement sampled every T seconds and held in between (a zero-order hold),

    x[k] = y(t_k),  t_k = k T,        y_out(t) = x[k]  for t_k <= t < t_k+1,

x a discrete state updated at t_k (Drake's periodic update, at t = 0 too); before the first sample
x = ``initial`` (the noise-free measurement at the start).

Ports: input ``y`` (1); output ``y_out`` (1, the held state, no feedthrough).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from .._scalar import template_system
from .latency import ShiftRegister

__all__ = ["SampleHold", "SampleHold_"]


@template_system("SampleHold_")
def SampleHold_(T):
    class Impl(ShiftRegister, LeafSystem_[T]):
        """x[k] = y(k T); y_out = x.

        Args:
            period: T [s] (> 0).
            initial: x before the first sample.
        Ports:
            input ``y`` (1); output ``y_out`` (1).
        """

        def _construct(self, period: float, initial: float = 0.0):
            if not period > 0.0:
                raise ValueError(f"SampleHold: period must be positive, got {period}")
            self._declare_register(T, 1, float(period), float(initial))

        period = property(lambda self: self._period)

    return Impl


SampleHold = SampleHold_[None]
