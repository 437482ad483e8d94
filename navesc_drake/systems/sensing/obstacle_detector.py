"""ObstacleDetector: the agent's online obstacle map (the paper's set K), grown by discoveries.

The map lives in this system's Context as abstract state holding an immutable ``MapState`` (the
ObstacleMap with k, the discovery log, the lidar's hit clusters), replaced whole by unrestricted updates:

* proximity: obstacle i is discovered exactly when the robot comes within ``range`` of its boundary. Each
  undiscovered obstacle has a witness function w_i(q) = d_i(q) - range (d_i: signed distance to the
  boundary), positive then non-positive, so the simulator isolates the crossing time; obstacles already
  within range at t = 0 are discovered by an initialization event.
* lidar: a periodic update at the scan rate ray-casts against the true obstacles (``lidar.scan``), clusters
  the hits, and maps each cluster with enough hits by its fitted circle or ellipse, refitting it as hits
  arrive. Clusters are associated with true obstacles only for the log (nearest centre), never for the fit.

Every map entry is inflated by ``inflation`` (robot radius + guard). After an update, k follows the
policy (a ``model.k_policy`` variant's ``next_k``; the adaptive policy checks phi with the true source potential, an oracle the
agent itself would not have). With ``bumpless`` the map's ``offset`` accumulates the jump
phi_new(q) - phi_old(q) at the robot, so that the measurement fed to the high-pass filter,
y = phi - offset, is continuous at the update: the filter's state is carried over to the new phi
(equivalent to resetting eta by the jump), and the step does not reach the integrator.

Ports: inputs ``q`` (2, the robot position) and ``f0`` (1, the measurement, for the bumpless offset);
output ``obstacle_map`` (abstract ObstacleMap). Float only: event-driven map building is not differentiable
(and Linearize refuses abstract state); linearise a Diagram without it.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import (
    EventStatus,
    LeafSystem,
    UnrestrictedUpdateEvent,
    WitnessFunctionDirection,
)

from ...model import lidar
from ...model.detection import Lidar, Proximity
from ...model.k_policy import Increment
from ...model.navigation import ObstacleMap, phi_value

__all__ = ["MapState", "ObstacleDetector"]


@dataclasses.dataclass(frozen=True)
class MapState:
    """Everything the detector knows, replaced whole at each update."""

    map: ObstacleMap
    discovered: tuple  # indices (into the true world) of discovered obstacles, in order
    log: tuple  # one dict per map update
    entries: tuple = ()  # for each map obstacle beyond the initial ones: the world index it came from
    clusters: object = None  # lidar.HitClusters
    cluster_entry: tuple = ()  # for each cluster: index into map.obstacles, or -1 if not mapped yet
    cluster_fit: tuple = ()  # for each cluster: its fitted shape (not inflated), or None
    history: tuple = ()  # the map after each update, in the order of ``log``


class ObstacleDetector(LeafSystem):
    """Discovers the unknown obstacles of ``world`` and keeps the agent's map.

    Args:
        world: the true World; its obstacles with ``known`` False are the ones to discover.
        initial_map: the agent's ObstacleMap at t = 0 (the known obstacles, inflated).
        field: the SourceField (used only by the adaptive k policy's check, an oracle).
        detection: a ``model.detection`` variant (Proximity or Lidar).
        k_policy: a ``model.k_policy`` variant (default: the paper's Increment).
        inflation: margin added to every discovered obstacle [m].
        bumpless: keep the measurement y = phi - offset continuous at each update.
    """

    def __init__(self, world, initial_map: ObstacleMap, field, detection, k_policy=None,
                 inflation: float = 0.0, bumpless: bool = True):
        super().__init__()
        if not isinstance(detection, (Proximity, Lidar)):
            raise TypeError(f"ObstacleDetector: detection must be Proximity or Lidar, got {detection!r}")
        self._world = world
        self._field = field
        self._detection = detection
        self._policy = Increment() if k_policy is None else k_policy
        self._inflation = float(inflation)
        self._bumpless = bool(bumpless)
        self._n_initial = len(initial_map.obstacles)
        self._unknown = [i for i, o in enumerate(world.obstacles) if not o.known]
        init = MapState(initial_map, (), (), (), lidar.HitClusters(), ())
        self._state = self.DeclareAbstractState(Value[object](init))
        self.DeclareVectorInputPort("q", 2)
        self.DeclareVectorInputPort("f0", 1)
        self.DeclareAbstractOutputPort(
            "obstacle_map",
            lambda: Value[object](initial_map),
            self._calc_map,
            prerequisites_of_calc={self.abstract_state_ticket(self._state)},
        )
        self._witnesses = []
        if isinstance(detection, Proximity):
            for i in self._unknown:
                self._witnesses.append(
                    self.MakeWitnessFunction(
                        f"within {detection.range:g} m of obstacle {i}",
                        WitnessFunctionDirection.kPositiveThenNonPositive,
                        lambda context, i=i: self._proximity(context, i),
                        UnrestrictedUpdateEvent(lambda context, event, state, i=i: self._on_proximity(context, state, i)),
                    )
                )
            self.DeclareInitializationUnrestrictedUpdateEvent(self._initially_within_range)
        else:
            self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / detection.rate, 0.0, self._on_scan)

    # -- helpers -------------------------------------------------------------------------------------
    def map_state(self, context) -> MapState:
        """The MapState held in ``context``: the map, the discovery log and the lidar's clusters."""
        return context.get_abstract_state(self._state).get_value()

    def _calc_map(self, context, output):
        output.set_value(self.map_state(context).map)

    def _q(self, context) -> np.ndarray:
        return np.asarray(self.get_input_port(0).Eval(context), dtype=float)

    def _proximity(self, context, i) -> float:
        if i in self.map_state(context).discovered:
            return 1.0
        q = self._q(context)
        return float(self._world.obstacles[i].signed_distance(q[0], q[1])) - self._detection.range

    def _with_obstacles(self, context, s: MapState, obstacles: tuple, kind: str, world_index, **extra) -> ObstacleMap:
        """The new map (k by the policy, bumpless offset) and its log record."""
        old = s.map
        new = dataclasses.replace(old, obstacles=obstacles)
        t = context.get_time()
        k = self._policy.next_k(new, self._field, t) if kind == "discovered" else old.k
        new = dataclasses.replace(new, k=k)
        offset = old.offset
        if self._bumpless:
            q = self._q(context)
            f0 = float(self.get_input_port(1).Eval(context)[0])
            offset += phi_value(new, f0, q[0], q[1]) - phi_value(old, f0, q[0], q[1])
        new = dataclasses.replace(new, offset=float(offset))
        record = {"time_s": float(t), "event": kind, "obstacle": int(world_index), "k_after": float(k),
                  "q": [float(v) for v in self._q(context)], **extra}
        return new, record

    def _discover(self, context, state, indices) -> None:
        s = self.map_state(context)
        for i in indices:
            if i in s.discovered:
                continue
            o = dataclasses.replace(self._world.obstacles[i], known=True).inflated(self._inflation)
            new, record = self._with_obstacles(context, s, s.map.obstacles + (o,), "discovered", i,
                                               witness_m=self._proximity(context, i))
            s = dataclasses.replace(s, map=new, discovered=s.discovered + (i,), log=s.log + (record,),
                                    entries=s.entries + (i,), history=s.history + (new,))
        state.get_mutable_abstract_state(self._state).set_value(s)

    def _on_proximity(self, context, state, i):
        self._discover(context, state, [i])
        return EventStatus.Succeeded()

    def _initially_within_range(self, context, state):
        q = self._q(context)
        near = [i for i in self._unknown
                if self._world.obstacles[i].signed_distance(q[0], q[1]) <= self._detection.range]
        self._discover(context, state, near)
        return EventStatus.Succeeded()

    def _nearest_world_obstacle(self, shape) -> int:
        d = [np.hypot(*(np.array(o.center) - np.array(shape.center))) for o in self._world.obstacles]
        return int(np.argmin(d))

    def _on_scan(self, context, state):
        cfg = self._detection
        s = self.map_state(context)
        # the range noise of scan n is drawn from a generator seeded by (seed, n): reproducible, no state
        n = int(round(context.get_time() * cfg.rate))
        rng = np.random.default_rng([cfg.seed, n])
        q = self._q(context)
        # ray-cast against the unknown obstacles only: the known ones are mapped already
        unknown_world = dataclasses.replace(
            self._world, obstacles=tuple(o for o in self._world.obstacles if not o.known)
        )
        pts, _, _ = lidar.scan(unknown_world, q, cfg.beams, cfg.max_range, cfg.noise_std, rng)
        if len(pts) == 0:
            return EventStatus.DidNothing()
        clusters, changed = s.clusters.add(pts, s.cluster_fit)
        grown = len(clusters.clusters) - len(s.cluster_entry)
        cluster_entry = list(s.cluster_entry) + [-1] * grown
        cluster_fit = list(s.cluster_fit) + [None] * grown
        s = dataclasses.replace(s, clusters=clusters)
        for c in sorted(changed):
            hits = clusters.clusters[c]
            if len(hits) < cfg.min_hits:
                continue
            fit = lidar.estimate(hits, cfg.fit)
            cluster_fit[c] = fit
            est = fit.inflated(self._inflation)
            world_index = self._nearest_world_obstacle(est)
            entry = cluster_entry[c]
            obstacles = list(s.map.obstacles)
            if entry >= 0 and obstacles[entry].same_as(est, 1e-3):
                continue  # the refit moved nothing by a millimetre: keep the map
            if entry < 0:
                obstacles.append(est)
                kind = "discovered"
                cluster_entry[c] = len(obstacles) - 1
            else:
                obstacles[entry] = est
                kind = "refined"
            new, record = self._with_obstacles(context, s, tuple(obstacles), kind, world_index,
                                               hits=int(len(hits)), estimate=est.describe())
            s = dataclasses.replace(
                s, map=new, log=s.log + (record,), history=s.history + (new,),
                discovered=s.discovered + ((world_index,) if kind == "discovered" else ()),
                entries=s.entries + ((world_index,) if kind == "discovered" else ()),
            )
        s = dataclasses.replace(s, cluster_entry=tuple(cluster_entry), cluster_fit=tuple(cluster_fit))
        state.get_mutable_abstract_state(self._state).set_value(s)
        return EventStatus.Succeeded()

    def DoGetWitnessFunctions(self, context):
        return self._witnesses

