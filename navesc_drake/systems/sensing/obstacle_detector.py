"""ObstacleDetector: the agent's online obstacle map (the paper's set K), grown by discoveries.

The map lives in this system's Context as abstract state holding an immutable ``MapState`` (the
ObstacleMap with k, the discovery log, the lidar's hit clusters), replaced whole by unrestricted updates
that apply the rules of ``model.online_map.OnlineMap``:

* proximity: obstacle i is discovered exactly when the robot comes within ``range`` of its boundary. Each
  undiscovered obstacle has a witness function w_i(q) = d_i(q) - range (d_i: signed distance to the
  boundary), positive then non-positive, so the simulator isolates the crossing time; obstacles already
  within range at t = 0 are discovered by an initialization event.
* lidar: a periodic update at the scan rate ray-casts against the true obstacles (``lidar.cast``) and
  applies the map rule of ``model.lidar_map`` (one cluster per obstacle, each cluster's fit accepted or
  refused). Clusters are associated with true obstacles only for the log (nearest centre), never for the fit.

Every map entry is inflated by ``inflation`` (robot radius + guard). After an update, k follows the
policy (a ``model.k_policy`` variant's ``next_k``; the adaptive policy checks phi with the true source potential, an oracle the
agent itself would not have). With ``bumpless`` the map's ``offset`` accumulates the jump of the filter's
signal at the robot (phi_new(q) - phi_old(q), or psi_new(q) - psi_old(q) when the filter reads the
LogBarrier), so that the measurement fed to the high-pass filter, signal - offset, is continuous at the
update: the filter's state is carried over to the new phi (equivalent to resetting eta by the jump), and the
step does not reach the integrator.

Ports: inputs ``q`` (n, the robot position) and ``f0`` (1, the measurement, for the bumpless offset);
output ``obstacle_map`` (abstract ObstacleMap). Float only: event-driven map building is not differentiable
(and Linearize refuses abstract state); linearise a Diagram without it.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import (
    EventStatus,
    LeafSystem,
    UnrestrictedUpdateEvent,
    WitnessFunctionDirection,
)

from ...model.navigation import ObstacleMap
from ...model.online_map import MapState, OnlineMap

__all__ = ["MapState", "ObstacleDetector"]


class ObstacleDetector(LeafSystem):
    """Discovers the unknown obstacles of ``world`` and keeps the agent's map.

    Args:
        world: the true World; its obstacles with ``known`` False are the ones to discover.
        initial_map: the agent's ObstacleMap at t = 0 (the known obstacles, inflated).
        field: the SourceField (used only by the adaptive k policy's check, an oracle).
        detection: a ``model.detection`` variant (Proximity or Lidar).
        k_policy: a ``model.k_policy`` variant (default: the paper's Increment).
        inflation: margin added to every discovered obstacle [m].
        bumpless: keep the filter's measurement continuous at each update.
        barrier: the filter reads the LogBarrier's psi (the offset is then a jump of psi, see ``OnlineMap``).
    """

    def __init__(self, world, initial_map: ObstacleMap, field, detection, k_policy=None,
                 inflation: float = 0.0, bumpless: bool = True, barrier: bool = False):
        super().__init__()
        try:
            self._rules = OnlineMap(world, initial_map, field, detection, k_policy, inflation, bumpless, barrier)
        except TypeError as err:
            raise TypeError(str(err).replace("OnlineMap", "ObstacleDetector")) from None
        self._state = self.DeclareAbstractState(Value[object](self._rules.initial()))
        self.DeclareVectorInputPort("q", len(world.workspace.center))
        self.DeclareVectorInputPort("f0", 1)
        self.DeclareAbstractOutputPort(
            "obstacle_map",
            lambda: Value[object](initial_map),
            self._calc_map,
            prerequisites_of_calc={self.abstract_state_ticket(self._state)},
        )
        self._witnesses = []
        if self._rules.is_proximity:
            for i in self._rules.unknown:
                self._witnesses.append(
                    self.MakeWitnessFunction(
                        f"within {detection.range:g} m of obstacle {i}",
                        WitnessFunctionDirection.kPositiveThenNonPositive,
                        lambda context, i=i: self._proximity(context, i),
                        UnrestrictedUpdateEvent(lambda context, event, state, i=i: self._discover(context, state, i)),
                    )
                )
            self.DeclareInitializationUnrestrictedUpdateEvent(self._discover)
        else:
            self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / detection.rate, 0.0, self._on_scan)

    @property
    def rules(self) -> OnlineMap:
        """The discovery rules this detector applies."""
        return self._rules

    def map_state(self, context) -> MapState:
        """The MapState held in ``context``: the map, the discovery log and the lidar's clusters."""
        return context.get_abstract_state(self._state).get_value()

    def _calc_map(self, context, output):
        output.set_value(self.map_state(context).map)

    def _q(self, context) -> np.ndarray:
        return np.asarray(self.get_input_port(0).Eval(context), dtype=float)

    def _f0(self, context) -> float:
        return float(self.get_input_port(1).Eval(context)[0])

    def _proximity(self, context, i) -> float:
        if i in self.map_state(context).discovered:
            return 1.0
        return self._rules.margin(i, self._q(context))

    def _set(self, state, s: MapState) -> None:
        state.get_mutable_abstract_state(self._state).set_value(s)

    def _discover(self, context, state, i=None):
        """Discover the obstacles within range: at t = 0, or at obstacle i's witness (i first; a tie: both at once)."""
        s, q = self.map_state(context), self._q(context)
        near = self._rules.within_range(s, q)
        if i is not None:
            near = [i] + [j for j in near if j != i]
        self._set(state, self._rules.discover(s, near, context.get_time(), q, self._f0(context)))
        return EventStatus.Succeeded()

    def _on_scan(self, context, state):
        s = self.map_state(context)
        new = self._rules.scan(s, context.get_time(), self._q(context), self._f0(context))
        if new is s:
            return EventStatus.DidNothing()
        self._set(state, new)
        return EventStatus.Succeeded()

    def DoGetWitnessFunctions(self, context):
        return self._witnesses
