"""HighPassFilter: the first-order washout filter of the ESC loop (the paper's Fig. ES_NV, HPF s/(s+h)).

    eta' = h (y - eta),      e = y - eta,      eta(0) = y(0)

Transfer function y -> e is s / (s + h): at the dither frequency omega its gain is
omega / sqrt(omega^2 + h^2) and its phase lead atan(h / omega). With ``initialize_from_input`` (default)
an initialization event sets eta(0) = y(0), so the loop starts with no washout transient.

Ports: input ``y`` (1); outputs ``e`` (1, direct feedthrough) and ``eta`` (1, the filter state).
"""

from __future__ import annotations

from pydrake.systems.framework import EventStatus, LeafSystem_

from .._scalar import basic_vector, template_system

__all__ = ["HighPassFilter", "HighPassFilter_"]


class WashoutPorts:
    """Mixin of both high-pass filters (this one and the DiscreteHighPassFilter): the input ``y``, the outputs
    ``e = y - eta`` (feedthrough) and ``eta``, and eta(0) = y(0); the class reads its state with ``_eta`` and
    ``_eta_vector``."""

    def _declare_washout(self, initialize_from_input):
        y = self.DeclareVectorInputPort("y", 1)
        state = {self.all_state_ticket()}
        self.DeclareVectorOutputPort("e", 1, self._calc_e, prerequisites_of_calc={y.ticket()} | state)
        self.DeclareVectorOutputPort("eta", 1, self._calc_eta, prerequisites_of_calc=state)
        if initialize_from_input:
            self.DeclareInitializationUnrestrictedUpdateEvent(self._initialize)

    def _initialize(self, context, state):
        self._eta_vector(state).SetAtIndex(0, self.get_input_port(0).Eval(context)[0])
        return EventStatus.Succeeded()

    def _calc_eta(self, context, output):
        output.SetAtIndex(0, self._eta(context))

    def _calc_e(self, context, output):
        output.SetAtIndex(0, self.get_input_port(0).Eval(context)[0] - self._eta(context))


@template_system("HighPassFilter_")
def HighPassFilter_(T):
    class Impl(WashoutPorts, LeafSystem_[T]):
        """e = y - eta with eta' = h (y - eta): the washout s / (s + h).

        Args:
            h: cut-off [rad/s], positive.
            initialize_from_input: eta(0) = y(0) by an initialization event.
        Ports:
            input ``y`` (1); outputs ``e`` (1), ``eta`` (1).
        """

        def _construct(self, h: float, initialize_from_input: bool = True):
            if not h > 0.0:
                raise ValueError(f"HighPassFilter: h must be positive, got {h}")
            self._h = float(h)
            self.DeclareContinuousState(basic_vector(T, [0.0]))
            self._declare_washout(bool(initialize_from_input))

        @property
        def h(self) -> float:
            return self._h

        def _eta(self, context):
            return context.get_continuous_state_vector().GetAtIndex(0)

        def _eta_vector(self, state):
            return state.get_mutable_continuous_state().get_mutable_vector()

        def DoCalcTimeDerivatives(self, context, derivatives):
            y = self.get_input_port(0).Eval(context)[0]
            derivatives.get_mutable_vector().SetAtIndex(0, self._h * (y - self._eta(context)))

    return Impl


HighPassFilter = HighPassFilter_[None]
