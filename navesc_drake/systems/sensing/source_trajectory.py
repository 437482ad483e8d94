"""SourceTrajectory: where the source is, p_s(t), for a sensor that reads it.

    p_s(t) = position                                    for t <= start_time
           = the point at arc length speed (t - start_time) along the waypoints' polyline
           = the last waypoint                           once it is reached

(the SourceField's closed form). A system of its own so that a Diagram computes p_s once per evaluation
however many equations read it, and so that the compiled path can put Drake's TrajectorySource in its
place (the same polyline, a binary search instead of one clamp per segment).

Ports: output ``p_s`` (2).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from ...model.source_field import SourceField
from .._scalar import set_vector, template_system

__all__ = ["SourceTrajectory", "SourceTrajectory_"]


@template_system("SourceTrajectory_")
def SourceTrajectory_(T):
    class Impl(LeafSystem_[T]):
        """p_s(t) of a SourceField.

        Args:
            field: the SourceField.
        Ports:
            output ``p_s`` (n, the field's dimension).
        """

        def _construct(self, field: SourceField):
            self._field = field
            self.DeclareVectorOutputPort("p_s", field.dimension, self._calc, prerequisites_of_calc={self.time_ticket()})

        @property
        def field(self) -> SourceField:
            return self._field

        def _calc(self, context, output):
            set_vector(output, self._field.source_position(context.get_time()))

    return Impl


SourceTrajectory = SourceTrajectory_[None]
