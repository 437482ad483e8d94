"""DiscreteHighPassFilter: the washout filter of the discretised ESC (the paper's robot runs), sampled at
T_s = 2 pi / omega_s with the exact zero-order-hold discretisation of eta' = h (y - eta):

    eta[n+1] = eta[n] + (1 - exp(-h T_s)) (y[n] - eta[n]),      e[n] = y[n] - eta[n],      eta[0] = y[0]

Ports: input ``y`` (1); outputs ``e`` (1, direct feedthrough) and ``eta`` (1, the filter state).
"""

from __future__ import annotations

import math

from pydrake.systems.framework import LeafSystem_

from .._scalar import basic_vector, template_system
from .high_pass_filter import WashoutPorts

__all__ = ["DiscreteHighPassFilter", "DiscreteHighPassFilter_"]


@template_system("DiscreteHighPassFilter_")
def DiscreteHighPassFilter_(T):
    class Impl(WashoutPorts, LeafSystem_[T]):
        """eta[n+1] = eta[n] + (1 - exp(-h T_s)) (y[n] - eta[n]); e = y - eta.

        Args:
            h: cut-off [rad/s].
            period: T_s [s].
            initialize_from_input: eta(0) = y(0) by an initialization event.
        Ports:
            input ``y`` (1); outputs ``e`` (1), ``eta`` (1).
        """

        def _construct(self, h: float, period: float, initialize_from_input: bool = True):
            if not (h > 0.0 and period > 0.0):
                raise ValueError(f"DiscreteHighPassFilter: h and period must be positive, got {h}, {period}")
            self._h = float(h)
            self._period = float(period)
            self._a = 1.0 - math.exp(-self._h * self._period)
            self._state = self.DeclareDiscreteState(basic_vector(T, [0.0]))
            self._declare_washout(bool(initialize_from_input))
            self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)

        h = property(lambda self: self._h)
        period = property(lambda self: self._period)

        def _eta(self, context):
            return context.get_discrete_state(self._state).GetAtIndex(0)

        def _eta_vector(self, state):
            return state.get_mutable_discrete_state().get_mutable_vector(0)

        def _update(self, context, discrete_state):
            y = self.get_input_port(0).Eval(context)[0]
            eta = self._eta(context)
            discrete_state.get_mutable_vector(0).SetAtIndex(0, eta + self._a * (y - eta))

    return Impl


DiscreteHighPassFilter = DiscreteHighPassFilter_[None]
