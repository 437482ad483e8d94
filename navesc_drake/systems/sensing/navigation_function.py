"""NavigationFunction: the Rimon-Koditschek potential evaluated from the measured f0.

    phi(q)      = f0 / (f0^k + beta(q))^(1/k),       beta = beta_0 prod_{i in K} beta_i
    grad phi(q) = (f0^k + beta)^(-1-1/k) (beta grad f0 - f0 grad beta / k)

The obstacle map (workspace, the known obstacles K) and the order k are an ObstacleMap held in the system's
Context (an abstract parameter), never on ``self``: ``set_obstacle_map(context, new_map)`` replaces it whole.
When the optional abstract input ``obstacle_map`` is connected (an ObstacleDetector's online map), that map
is used instead.

Ports: inputs ``q`` (n: 2, or 3 in space), ``f0`` (1), ``grad_f0`` (n, needed only by ``grad_phi``) and
``obstacle_map`` (abstract, optional); outputs ``phi`` (1), ``grad_phi`` (n), ``offset`` (1, the map's bumpless offset: 0 for a
fixed map) and ``y`` (1): phi - offset, the measurement the paper's high-pass filter reads, continuous at map
updates (a LogBarrier reads ``phi`` and ``offset`` instead: its offset is a jump of psi).
"""

from __future__ import annotations

from pydrake.common.value import Value
from pydrake.systems.framework import AbstractParameterIndex, LeafSystem_

from ...model.navigation import ObstacleMap, phi_and_gradient, phi_value
from .._scalar import set_vector, template_system

__all__ = ["NavigationFunction", "NavigationFunction_"]


@template_system("NavigationFunction_")
def NavigationFunction_(T):
    class Impl(LeafSystem_[T]):
        """phi(q) = f0 / (f0^k + beta(q))^(1/k) and its closed-form gradient.

        Args:
            obstacle_map: the default ObstacleMap (workspace, known obstacles, k), held in the Context.
        Ports:
            inputs ``q`` (n, the map's dimension), ``f0`` (1), ``grad_f0`` (n), ``obstacle_map`` (abstract,
            optional); outputs ``phi`` (1), ``grad_phi`` (n), ``offset`` (1), ``y`` (1, phi - offset).
        """

        def _construct(self, obstacle_map: ObstacleMap):
            self._map_index = self.DeclareAbstractParameter(Value[object](obstacle_map))
            n = obstacle_map.dimension
            q = self.DeclareVectorInputPort("q", n)
            f0 = self.DeclareVectorInputPort("f0", 1)
            g = self.DeclareVectorInputPort("grad_f0", n)
            self._map_port = self.DeclareAbstractInputPort("obstacle_map", Value[object](obstacle_map))
            map_tickets = {self._map_port.ticket(),
                           self.abstract_parameter_ticket(AbstractParameterIndex(self._map_index))}
            base = {q.ticket(), f0.ticket()} | map_tickets
            self.DeclareVectorOutputPort("phi", 1, self._calc_phi, prerequisites_of_calc=base)
            self.DeclareVectorOutputPort(
                "grad_phi",
                n,
                self._calc_grad_phi,
                prerequisites_of_calc=base | {g.ticket()},
            )
            self.DeclareVectorOutputPort("y", 1, self._calc_y, prerequisites_of_calc=base)
            self.DeclareVectorOutputPort("offset", 1, self._calc_offset, prerequisites_of_calc=map_tickets)

        def get_obstacle_map(self, context) -> ObstacleMap:
            """The map in use: the ``obstacle_map`` input if connected, else the parameter."""
            if self._map_port.HasValue(context):
                return self._map_port.Eval(context)
            return context.get_abstract_parameter(self._map_index).get_value()

        def set_obstacle_map(self, context, obstacle_map: ObstacleMap) -> None:
            """Replace the map held in ``context`` (the parameter; a connected input takes precedence)."""
            context.get_mutable_abstract_parameter(self._map_index).set_value(obstacle_map)

        def _inputs(self, context):
            """The map in use, q and f0."""
            m = self.get_obstacle_map(context)
            return m, self.get_input_port(0).Eval(context), self.get_input_port(1).Eval(context)[0]

        def _calc_phi(self, context, output):
            m, q, f0 = self._inputs(context)
            output.SetAtIndex(0, phi_value(m, f0, *q))

        def _calc_y(self, context, output):
            m, q, f0 = self._inputs(context)
            output.SetAtIndex(0, phi_value(m, f0, *q) - m.offset)

        def _calc_offset(self, context, output):
            output.SetAtIndex(0, self.get_obstacle_map(context).offset)

        def _calc_grad_phi(self, context, output):
            m, q, f0 = self._inputs(context)
            g = self.get_input_port(2).Eval(context)
            set_vector(output, phi_and_gradient(m, f0, tuple(g), *q)[1])

    return Impl


NavigationFunction = NavigationFunction_[None]
