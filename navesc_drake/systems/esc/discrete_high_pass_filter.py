"""DiscreteHighPassFilter: the washout filter of the discretised ESC (the paper's robot runs), sampled at
T_s = 2 pi / omega_s with the exact zero-order-hold discretisation of eta' = h (y - eta):

    eta[n+1] = eta[n] + (1 - exp(-h T_s)) (y[n] - eta[n]),      e[n] = y[n] - eta[n],      eta[0] = y[0]

Ports: input ``y`` (1); outputs ``e`` (1, direct feedthrough) and ``eta`` (1, the filter state).
"""

from __future__ import annotations

import math

from pydrake.systems.framework import EventStatus, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .._scalar import basic_vector

__all__ = ["DiscreteHighPassFilter", "DiscreteHighPassFilter_"]


@TemplateSystem.define("DiscreteHighPassFilter_")
def DiscreteHighPassFilter_(T):
    class Impl(LeafSystem_[T]):
        """eta[n+1] = eta[n] + (1 - exp(-h T_s)) (y[n] - eta[n]); e = y - eta.

        Args:
            h: cut-off [rad/s].
            period: T_s [s].
            initialize_from_input: eta(0) = y(0) by an initialization event.
        Ports:
            input ``y`` (1); outputs ``e`` (1), ``eta`` (1).
        """

        def _construct(self, h: float, period: float, initialize_from_input: bool = True, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not (h > 0.0 and period > 0.0):
                raise ValueError(f"DiscreteHighPassFilter: h and period must be positive, got {h}, {period}")
            self._h = float(h)
            self._period = float(period)
            self._initialize_from_input = bool(initialize_from_input)
            self._a = 1.0 - math.exp(-self._h * self._period)
            self._state = self.DeclareDiscreteState(basic_vector(T, [0.0]))
            y = self.DeclareVectorInputPort("y", 1)
            self.DeclareVectorOutputPort(
                "e", 1, self._calc_e, prerequisites_of_calc={y.ticket(), self.all_state_ticket()}
            )
            self.DeclareVectorOutputPort(
                "eta", 1, self._calc_eta, prerequisites_of_calc={self.all_state_ticket()}
            )
            self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)
            if self._initialize_from_input:
                self.DeclareInitializationUnrestrictedUpdateEvent(self._initialize)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._h, other._period, other._initialize_from_input, converter=converter)

        h = property(lambda self: self._h)
        period = property(lambda self: self._period)

        def _initialize(self, context, state):
            y = self.get_input_port(0).Eval(context)[0]
            state.get_mutable_discrete_state().get_mutable_vector(0).SetAtIndex(0, y)
            return EventStatus.Succeeded()

        def _update(self, context, discrete_state):
            y = self.get_input_port(0).Eval(context)[0]
            eta = context.get_discrete_state(self._state).GetAtIndex(0)
            discrete_state.get_mutable_vector(0).SetAtIndex(0, eta + self._a * (y - eta))

        def _calc_eta(self, context, output):
            output.SetAtIndex(0, context.get_discrete_state(self._state).GetAtIndex(0))

        def _calc_e(self, context, output):
            y = self.get_input_port(0).Eval(context)[0]
            output.SetAtIndex(0, y - context.get_discrete_state(self._state).GetAtIndex(0))

    return Impl


DiscreteHighPassFilter = DiscreteHighPassFilter_[None]
