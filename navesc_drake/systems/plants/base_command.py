"""BaseCommand: a holonomic base's velocity interface, from a commanded world velocity to the body twist
its drive is asked for.

    1. linear limit: v = v_cmd / max(1, |v_cmd| / v_max)  ("norm", the MPO-500's 0.8 m/s), or
       v = clip(v_cmd, -v_max, v_max) per axis            ("axes", the omni robot's 0.6 m/s);
    2. heading held by feedback: Omega_cmd = -k_theta (theta - theta_0);
    3. into the body frame: (v_bx, v_by) = R(theta)^T v.

Ports: inputs ``velocity`` (2, world frame) and ``pose`` (3: x, y, theta); output ``twist`` (3: v_bx, v_by,
Omega_cmd). The WheeledPlant turns the twist into wheel speeds within their own limit. Kept apart from the
plant because every wheel's equation reads the twist: compiled, a separate system computes it once.
"""

from __future__ import annotations

import pydrake.math as dmath
from pydrake.systems.framework import LeafSystem_

from ...model.wheel_geometry import WheelGeometry
from .._scalar import set_vector, template_system

__all__ = ["BaseCommand", "BaseCommand_"]


@template_system("BaseCommand_")
def BaseCommand_(T):
    class Impl(LeafSystem_[T]):
        """The body twist (R(theta)^T lim(v_cmd), -k_theta (theta - theta_0)) for a world velocity command.

        Args:
            geometry: the WheelGeometry (linear limit and its kind, heading gain).
            heading: theta_0, the heading held [rad].
        Ports:
            inputs ``velocity`` (2), ``pose`` (3); output ``twist`` (3).
        """

        def _construct(self, geometry: WheelGeometry, heading: float = 0.0):
            self._geometry = geometry
            self._heading = float(heading)
            self.DeclareVectorInputPort("velocity", 2)
            self.DeclareVectorInputPort("pose", 3)
            self.DeclareVectorOutputPort("twist", 3, self._calc)

        def twist(self, theta, v):
            """Steps 1 to 3 for world velocity v at heading theta."""
            g = self._geometry
            vx, vy = v[0], v[1]
            if g.limit_kind == "norm":
                s = dmath.max(1.0, dmath.sqrt(vx * vx + vy * vy + 1e-30) / g.linear_limit)
                vx, vy = vx / s, vy / s
            else:
                vx = dmath.min(dmath.max(vx, -g.linear_limit), g.linear_limit)
                vy = dmath.min(dmath.max(vy, -g.linear_limit), g.linear_limit)
            c, s_ = dmath.cos(theta), dmath.sin(theta)
            return c * vx + s_ * vy, -s_ * vx + c * vy, -g.heading_gain * (theta - self._heading)

        def _calc(self, context, output):
            v = self.get_input_port(0).Eval(context)
            pose = self.get_input_port(1).Eval(context)
            set_vector(output, self.twist(pose[2], v))

    return Impl


BaseCommand = BaseCommand_[None]
