"""CollisionMonitor: stops the simulation the moment the robot touches a real obstacle or the wall.

One witness function per shape of the true world, w_i = the footprint's clearance to shape i (for the
particle's point footprint, beta_i(q) itself: positive in free space), triggering positive then
non-positive; its event ends the simulation (EventStatus.ReachedTermination), so the run stops at the
isolated crossing time, before any NaN can come out of phi. The obstacles checked are the real ones (known
or not, not inflated): a collision is a result of the run, not an error.

Port: input ``q`` (n, the world's dimension) for a point footprint or a ball in space (its clearance the
distance less the radius), or ``pose`` (3: x, y, theta) for a planar circle or rectangle.
Float only (events).
"""

from __future__ import annotations

from pydrake.systems.framework import EventStatus, LeafSystem, PublishEvent, WitnessFunctionDirection

from ...model.footprint import Point

__all__ = ["CollisionMonitor"]


class CollisionMonitor(LeafSystem):
    """Ends the simulation when the robot's clearance to some shape of the true world reaches 0.

    Args:
        world: the true World (every obstacle, known or not).
        footprint: a ``model.footprint`` variant; None or a Point watches beta_i(q) at the position.
    """

    def __init__(self, world, footprint=None):
        super().__init__()
        self._world = world
        self._footprint = None if footprint is None or type(footprint) is Point else footprint
        self._radius = None  # in space a footprint is a ball: the clearance is the distance less its radius
        if self._footprint is not None and len(world.workspace.center) == 3:
            self._footprint, self._radius = None, float(footprint.radius)
        if self._footprint is None:
            self.DeclareVectorInputPort("q", len(world.workspace.center))
        else:
            self.DeclareVectorInputPort("pose", 3)
        shapes = [("the wall", world.workspace)] + [(f"obstacle {i}", o) for i, o in enumerate(world.obstacles)]
        self._witnesses = [
            self.MakeWitnessFunction(
                f"robot touches {name}",
                WitnessFunctionDirection.kPositiveThenNonPositive,
                lambda context, shape=shape: self.clearance(context, shape),
                PublishEvent(lambda context, event, name=name: EventStatus.ReachedTermination(self, f"robot touches {name}")),
            )
            for name, shape in shapes
        ]

    def clearance(self, context, shape) -> float:
        """The witness of ``shape``: beta(q) for a point, the footprint's signed clearance otherwise."""
        q = self.get_input_port(0).Eval(context)
        if self._radius is not None:
            return shape.distance_at(*(float(v) for v in q)) - self._radius
        if self._footprint is None:
            return float(shape.beta(*q))
        return self._footprint.clearance_at(shape, float(q[0]), float(q[1]), float(q[2]))

    def DoGetWitnessFunctions(self, context):
        return self._witnesses
