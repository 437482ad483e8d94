"""HighPassFilter: the first-order washout filter of the ESC loop (the paper's Fig. ES_NV, HPF s/(s+h)).

    eta' = h (y - eta),      e = y - eta,      eta(0) = y(0)

Transfer function y -> e is s / (s + h): at the dither frequency omega its gain is
omega / sqrt(omega^2 + h^2) and its phase lead atan(h / omega). With ``initialize_from_input`` (default)
an initialization event sets eta(0) = y(0), so the loop starts with no washout transient.

Ports: input ``y`` (1); outputs ``e`` (1, direct feedthrough) and ``eta`` (1, the filter state).
"""

from __future__ import annotations

from pydrake.systems.framework import EventStatus, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .._scalar import basic_vector

__all__ = ["HighPassFilter", "HighPassFilter_"]


@TemplateSystem.define("HighPassFilter_")
def HighPassFilter_(T):
    class Impl(LeafSystem_[T]):
        """e = y - eta with eta' = h (y - eta): the washout s / (s + h).

        Args:
            h: cut-off [rad/s], positive.
            initialize_from_input: eta(0) = y(0) by an initialization event.
        Ports:
            input ``y`` (1); outputs ``e`` (1), ``eta`` (1).
        """

        def _construct(self, h: float, initialize_from_input: bool = True, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not h > 0.0:
                raise ValueError(f"HighPassFilter: h must be positive, got {h}")
            self._h = float(h)
            self._initialize_from_input = bool(initialize_from_input)
            self.DeclareContinuousState(basic_vector(T, [0.0]))
            y = self.DeclareVectorInputPort("y", 1)
            self.DeclareVectorOutputPort(
                "e",
                1,
                self._calc_e,
                prerequisites_of_calc={y.ticket(), self.all_state_ticket()},
            )
            self.DeclareVectorOutputPort(
                "eta", 1, self._calc_eta, prerequisites_of_calc={self.all_state_ticket()}
            )
            if self._initialize_from_input:
                self.DeclareInitializationUnrestrictedUpdateEvent(self._initialize)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._h, other._initialize_from_input, converter=converter)

        @property
        def h(self) -> float:
            return self._h

        def _initialize(self, context, state):
            y = self.get_input_port(0).Eval(context)[0]
            state.get_mutable_continuous_state().get_mutable_vector().SetAtIndex(0, y)
            return EventStatus.Succeeded()

        def DoCalcTimeDerivatives(self, context, derivatives):
            y = self.get_input_port(0).Eval(context)[0]
            eta = context.get_continuous_state_vector().GetAtIndex(0)
            derivatives.get_mutable_vector().SetAtIndex(0, self._h * (y - eta))

        def _calc_eta(self, context, output):
            output.SetAtIndex(0, context.get_continuous_state_vector().GetAtIndex(0))

        def _calc_e(self, context, output):
            y = self.get_input_port(0).Eval(context)[0]
            eta = context.get_continuous_state_vector().GetAtIndex(0)
            output.SetAtIndex(0, y - eta)

    return Impl


HighPassFilter = HighPassFilter_[None]
