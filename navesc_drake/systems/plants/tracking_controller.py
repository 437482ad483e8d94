"""TrackingController: a wheeled robot following the ESC's probe reference within its limits.

    v_cmd = v_ref + K_p (q_ref - q)

(feed-forward of the reference velocity plus proportional feedback on the position error). The plant then
applies its limits; the sensor reads at the robot's actual position q, never at q_ref.

Ports: inputs ``reference`` (2), ``reference_velocity`` (2) and ``q`` (2); output ``velocity`` (2).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from .._scalar import set_vector, template_system

__all__ = ["TrackingController", "TrackingController_"]


@template_system("TrackingController_")
def TrackingController_(T):
    class Impl(LeafSystem_[T]):
        """v_cmd = v_ref + K_p (q_ref - q).

        Args:
            gain: K_p [1/s].
        Ports:
            inputs ``reference``, ``reference_velocity``, ``q`` (2 each); output ``velocity`` (2).
        """

        def _construct(self, gain: float):
            self._gain = float(gain)
            self.DeclareVectorInputPort("reference", 2)
            self.DeclareVectorInputPort("reference_velocity", 2)
            self.DeclareVectorInputPort("q", 2)
            self.DeclareVectorOutputPort("velocity", 2, self._calc)

        def _calc(self, context, output):
            r = self.get_input_port(0).Eval(context)
            v = self.get_input_port(1).Eval(context)
            q = self.get_input_port(2).Eval(context)
            set_vector(output, (v[0] + self._gain * (r[0] - q[0]), v[1] + self._gain * (r[1] - q[1])))

    return Impl


TrackingController = TrackingController_[None]
