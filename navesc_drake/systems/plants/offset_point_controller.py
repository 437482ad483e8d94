"""OffsetPointController: a differential drive following the ESC's probe reference with its point b
ahead of the axle, by feedback linearisation (``model.unicycle``):

    q_b = (x, y) + b (cos theta, sin theta)
    u = v_ref + k (q_ref - q_b)
    (v, Omega) = (cos theta u_x + sin theta u_y, (-sin theta u_x + cos theta u_y) / b)

so that q_b' = u, and q_b - q_ref decays as exp(-k t), while the wheels follow their command within their
limit (the plant scales both wheels together, keeping the turn ratio). The heading is the internal
dynamics: the axle trails b behind the point it steers.

Ports: inputs ``reference`` (2), ``reference_velocity`` (2) and ``pose`` (3: x, y, theta of the axle);
output ``twist`` (2: v, Omega).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from ...model.unicycle import offset_point, offset_point_twist
from .._scalar import set_vector, template_system

__all__ = ["OffsetPointController", "OffsetPointController_"]


@template_system("OffsetPointController_")
def OffsetPointController_(T):
    class Impl(LeafSystem_[T]):
        """(v, Omega) = M(theta)^-1 (v_ref + k (q_ref - q_b)), q_b the point b ahead of the axle.

        Args:
            gain: k [1/s] (0: feed-forward only).
            offset: b [m], nonzero.
        Ports:
            inputs ``reference`` (2), ``reference_velocity`` (2), ``pose`` (3); output ``twist`` (2).
        """

        def _construct(self, gain: float, offset: float):
            self._gain, self._offset = float(gain), float(offset)
            if self._offset == 0.0:
                raise ValueError("the offset point must lie ahead of the axle (b != 0)")
            self.DeclareVectorInputPort("reference", 2)
            self.DeclareVectorInputPort("reference_velocity", 2)
            self.DeclareVectorInputPort("pose", 3)
            self.DeclareVectorOutputPort("twist", 2, self._calc)

        def twist(self, reference, reference_velocity, pose):
            """(v, Omega) for the reference, its velocity and the axle's pose."""
            k, b = self._gain, self._offset
            bx, by = offset_point(pose[0], pose[1], pose[2], b)
            u_x = reference_velocity[0] + k * (reference[0] - bx)
            u_y = reference_velocity[1] + k * (reference[1] - by)
            return offset_point_twist(pose[2], u_x, u_y, b)

        def _calc(self, context, output):
            set_vector(output, self.twist(self.get_input_port(0).Eval(context), self.get_input_port(1).Eval(context),
                                          self.get_input_port(2).Eval(context)))

    return Impl


OffsetPointController = OffsetPointController_[None]
