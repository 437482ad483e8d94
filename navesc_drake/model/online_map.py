"""The agent's online obstacle map (the paper's set K) and the rules that grow it: pure functions of the
map state, the time, the robot position and the measured f0, with no Drake system in sight.

One ``OnlineMap`` holds the rules of one run (the true world, the detection model, the k policy, the
inflation, bumpless transfer); its ``MapState`` is immutable and every update returns a new one:

* proximity: obstacle i is discovered exactly when the robot comes within ``range`` of its boundary,
  i.e. when its margin m_i(q) = d_i(q) - range (d_i: signed distance to the boundary) turns non-positive;
  ``margins`` gives m_i for the undiscovered obstacles, so that a simulator can locate the crossing;
* lidar: a scan ray-casts against the true obstacles (``lidar.cast``); ``lidar_map.LidarMapRule`` places
  its hits in clusters (one per obstacle: a scan's hits merged with the clusters they overlap and are one
  obstacle with) and accepts or refuses each cluster's fit. The map follows the clusters: one entry per
  cluster with an accepted fit, added ("discovered", k by the policy), moved ("refined", when it moves by
  a millimetre or by the fit's own standard error, whichever is more), removed when its cluster merges
  into another ("merged", k kept) or when a beam crosses it ("withdrawn", k kept).

Every map entry is inflated by ``inflation``. After a discovery k follows the policy (``k_policy``'s
``next_k``; the adaptive policy reads the true source field, an oracle the agent itself would not have).
With ``bumpless`` the map's ``offset`` accumulates the jump of the filter's signal at the robot,
m(phi_new(q)) - m(phi_old(q)), so that the measurement m(phi) - offset fed to the high-pass filter is
continuous at the update. m is phi itself for the paper's loop, and the log barrier's psi for the
non-stalling loop (``barrier``). The offset must live in the signal's own units: an offset in phi moves the
barrier's pole from phi = 1 to phi = 1 + offset, and after a jump to a larger k (phi ~ 0.999 far from
the source) the barrier's gain 1 / (1 - phi + offset) collapses to about 1 / offset and the loop stalls
at the wall (measured on 100 random unknown worlds with w = 1 and k >= 3 from the first discovery: 12
runs stalled so with the offset in phi, one with no offset).

The ObstacleDetector system and the event-driven runner both apply these rules, so the two agree by
construction on what an update does; they differ only in how they find the time of the event.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from . import lidar, lidar_map
from .detection import Lidar, Proximity
from .k_policy import Increment
from .log_barrier import psi
from .navigation import ObstacleMap, phi_value
from .shapes import distance

__all__ = ["MapState", "OnlineMap"]


@dataclasses.dataclass(frozen=True)
class MapState:
    """Everything the agent knows, replaced whole at each update."""

    map: ObstacleMap
    discovered: tuple  # indices (into the true world) of discovered obstacles, in order
    log: tuple  # one dict per map update
    entries: tuple = ()  # for each map obstacle beyond the initial ones: the world index it came from
    clusters: object = None  # lidar_map.HitClusters (each cluster's hits and accepted fit)
    cluster_entry: tuple = ()  # for each cluster: index into map.obstacles, or -1 if not mapped
    history: tuple = ()  # the map after each update, in the order of ``log``


class OnlineMap:
    """The discovery rules of one run.

    Args:
        world: the true World; its obstacles with ``known`` False are the ones to discover.
        initial_map: the agent's ObstacleMap at t = 0 (the known obstacles, inflated).
        field: the SourceField (used only by the adaptive k policy's check, an oracle).
        detection: a ``model.detection`` variant with something to detect (Proximity or Lidar).
        k_policy: a ``model.k_policy`` variant (default: the paper's Increment).
        inflation: margin added to every discovered obstacle [m].
        bumpless: keep the filter's measurement continuous at each update.
        barrier: the filter reads the log barrier's psi(phi) (the non-stalling loop), so the bumpless
            offset is a jump of psi; else of phi.
    """

    def __init__(self, world, initial_map: ObstacleMap, field, detection, k_policy=None,
                 inflation: float = 0.0, bumpless: bool = True, barrier: bool = False):
        if not isinstance(detection, (Proximity, Lidar)):
            raise TypeError(f"OnlineMap: detection must be Proximity or Lidar, got {detection!r}")
        self.world = world
        self.initial_map = initial_map
        self.field = field
        self.detection = detection
        self.policy = Increment() if k_policy is None else k_policy
        self.inflation = float(inflation)
        self.bumpless = bool(bumpless)
        self.barrier = bool(barrier)
        self.unknown = tuple(i for i, o in enumerate(world.obstacles) if not o.known)
        self._unknown_world = dataclasses.replace(world, obstacles=tuple(world.obstacles[i] for i in self.unknown))
        self.lidar_rule = None if self.is_proximity else lidar_map.LidarMapRule.of(detection, world.dimension)

    @property
    def is_proximity(self) -> bool:
        """Discovery by proximity (a state event), else by periodic lidar scans."""
        return isinstance(self.detection, Proximity)

    @property
    def max_entries(self) -> int:
        """The most map entries beyond the initial ones that a compiled run holds slots for: one per unknown
        obstacle by proximity; for the lidar one per obstacle, and as many again for clusters of one
        obstacle not merged yet, or phantoms (a map beyond it runs on the modular path)."""
        return len(self.unknown) * (1 if self.is_proximity else 2)

    @property
    def likely_entries(self) -> int:
        """The entries a run usually holds (at most ``max_entries``): by proximity all of them; for the
        lidar one per obstacle and one more, a cluster not merged yet (a compiled map holds this many slots
        first: every slot costs each evaluation, and is built again with ``max_entries`` if the map
        outgrows it)."""
        return self.max_entries if self.is_proximity else min(len(self.unknown) + 1, self.max_entries)

    def initial(self) -> MapState:
        """The state at t = 0, before any discovery."""
        return MapState(self.initial_map, (), (), (), lidar_map.HitClusters(), ())

    def margins(self, s: MapState, *p) -> np.ndarray:
        """m_i = d_i(q) - range for each undiscovered unknown obstacle i (rows), at the points of
        coordinates p (columns; scalars give one column). Empty rows when nothing is left to discover."""
        p = tuple(np.atleast_1d(np.asarray(c, dtype=float)) for c in p)
        rows = [self.world.obstacles[i].signed_distance(*p) - self.detection.range for i in self.undiscovered(s)]
        return np.array(rows).reshape(len(rows), len(p[0]))

    def mapped_shape(self, i: int):
        """The map entry of world obstacle i once discovered by proximity: the true shape, inflated."""
        return dataclasses.replace(self.world.obstacles[i], known=True).inflated(self.inflation)

    def margin(self, i: int, q) -> float:
        """m_i(q) = d_i(q) - range for world obstacle i at one point, in floats."""
        return float(self.world.obstacles[i].signed_distance(*q)) - self.detection.range

    def undiscovered(self, s: MapState) -> tuple:
        """The world indices of the unknown obstacles not discovered yet."""
        return tuple(i for i in self.unknown if i not in s.discovered)

    def _with_obstacles(self, s: MapState, obstacles: tuple, entries: tuple, kind: str, world_index, t, q, f0,
                        **extra) -> MapState:
        """``s`` with the new map (k by the policy, bumpless offset) of ``obstacles``, the world index of each
        entry beyond the initial ones (``entries``, also the ones discovered), and its log record."""
        old = s.map
        new = dataclasses.replace(old, obstacles=obstacles)
        k = self.policy.next_k(new, self.field, t) if kind == "discovered" else old.k
        new = dataclasses.replace(new, k=k)
        offset = old.offset
        if self.bumpless:
            signal = (lambda v: float(psi(v))) if self.barrier else (lambda v: v)
            offset += signal(phi_value(new, f0, *q)) - signal(phi_value(old, f0, *q))
        new = dataclasses.replace(new, offset=float(offset))
        record = {"time_s": float(t), "event": kind, "obstacle": int(world_index), "k_after": float(k),
                  "q": [float(v) for v in q], **extra}
        return dataclasses.replace(s, map=new, log=s.log + (record,), history=s.history + (new,), entries=entries,
                                   discovered=entries)

    def discover(self, s: MapState, indices, t: float, q, f0: float) -> MapState:
        """``s`` with the world obstacles ``indices`` discovered at time t, robot at q, measuring f0."""
        q = np.asarray(q, dtype=float)
        for i in indices:
            if i in s.discovered:
                continue
            s = self._with_obstacles(s, s.map.obstacles + (self.mapped_shape(i),), s.entries + (i,), "discovered", i,
                                     t, q, f0, witness_m=self.margin(i, q))
        return s

    def within_range(self, s: MapState, q) -> list:
        """The undiscovered obstacles whose margin at q is already non-positive (at t = 0)."""
        m = self.margins(s, *q)[:, 0]
        return [i for i, mi in zip(self.undiscovered(s), m) if mi <= 0.0]

    def scan(self, s: MapState, t: float, q, f0: float) -> MapState:
        """``s`` after the lidar scan taken at time t from q (the same object if the scan saw nothing new;
        a state with the same ``map`` object if it changed only the clusters).

        The range noise of scan n = round(t rate) is drawn from a generator seeded by (seed, n):
        reproducible, and independent of when or how often the scan is computed. The clusters follow
        ``lidar_map.LidarMapRule.update``; the map follows the clusters (``_follow_clusters``)."""
        cfg = self.detection
        n = int(round(t * cfg.rate))
        rng = np.random.default_rng([cfg.seed, n])
        q = np.asarray(q, dtype=float)
        # ray-cast against the unknown obstacles only (the known ones are mapped already), and of those
        # only the ones whose bounding disc (ball) reaches within range: a beam's hit on any other lies beyond
        # max_range, where the scan keeps nothing, so the hits are the same
        within = tuple(o for o in self._unknown_world.obstacles
                       if distance(q, o.center) - o.bounding_radius <= cfg.max_range)
        if not within:
            return s
        world = dataclasses.replace(self._unknown_world, obstacles=within)
        clusters, change = self.lidar_rule.update(s.clusters, lidar.cast(world, q, cfg.beams, cfg.max_range,
                                                                          cfg.noise_std, rng))
        if change is None:
            return s
        return self._follow_clusters(dataclasses.replace(s, clusters=clusters), change, t, q, f0)

    def _follow_clusters(self, s: MapState, change, t, q, f0) -> MapState:
        """The map after the clusters changed: one entry per cluster with a fit, inflated. Where clusters
        merged, the entry of the earliest stays and the others leave the map ("merged", k kept); a changed
        cluster's fit enters the map ("discovered", k by the policy) or moves its entry ("refined", see
        ``_map_fit``); a cluster whose fit a beam crossed leaves it ("withdrawn", k kept). One log record
        per change, in that order."""
        sources, changed = change
        held = [sorted(e for e in (s.cluster_entry[i] for i in src) if e >= 0) for src in sources]
        gone = sorted((g, h[0]) for h in held for g in h[1:])  # (entry leaving, the entry it merges into)
        for g, kept in reversed(gone):  # from the last entry down: the indices below stay valid
            s = self._remove_entry(s, g, kept, t, q, f0)
        removed = [g for g, _ in gone]
        entry = [h[0] - sum(g < h[0] for g in removed) if h else -1 for h in held]
        for c in sorted(changed):
            if s.clusters.clusters[c].fit is not None:
                s, entry[c] = self._map_fit(s, s.clusters.clusters[c], entry[c], t, q, f0)
            elif entry[c] >= 0:  # its fit is no longer borne out: the entry leaves the map
                s = self._remove_entry(s, entry[c], None, t, q, f0)
                entry = [-1 if e == entry[c] else e - 1 if e > entry[c] else e for e in entry]
        return dataclasses.replace(s, cluster_entry=tuple(entry))

    def _remove_entry(self, s: MapState, gone: int, kept, t, q, f0) -> MapState:
        """``s`` without map entry ``gone``: merged into entry ``kept`` (their clusters are one now), or
        withdrawn (``kept`` None: its cluster's hits no longer bear its fit out)."""
        n0 = len(self.initial_map.obstacles)
        obstacles = s.map.obstacles[:gone] + s.map.obstacles[gone + 1:]
        kind, world_index = ("withdrawn", s.entries[gone - n0]) if kept is None else ("merged", s.entries[kept - n0])
        return self._with_obstacles(s, obstacles, s.entries[:gone - n0] + s.entries[gone - n0 + 1:], kind, world_index,
                                    t, q, f0, removed=s.map.obstacles[gone].describe())

    def _map_fit(self, s: MapState, cluster, entry: int, t, q, f0):
        """(``s`` with the cluster's fit in the map at ``entry`` (-1: a new entry), the entry's index). An
        entry moves only when the fit differs from it by a millimetre, or by the fit's own standard error
        if that is more: a refit within its uncertainty is no news."""
        est = cluster.fit.inflated(self.inflation)
        obstacles = list(s.map.obstacles)
        if entry >= 0 and obstacles[entry].same_as(est, max(1e-3, cluster.fit_error)):
            return s, entry
        world_index = int(np.argmin([distance(o.center, est.center) for o in self.world.obstacles]))  # the nearest
        n0 = len(self.initial_map.obstacles)
        entries = list(s.entries)
        if entry < 0:
            obstacles.append(est)
            entries.append(world_index)
            kind, entry = "discovered", len(obstacles) - 1
        else:
            obstacles[entry] = est
            entries[entry - n0] = world_index
            kind = "refined"
        return self._with_obstacles(s, tuple(obstacles), tuple(entries), kind, world_index, t, q, f0,
                                    hits=int(len(cluster.points)), estimate=est.describe()), entry
