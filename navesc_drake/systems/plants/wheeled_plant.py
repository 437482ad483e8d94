"""WheeledPlant: a holonomic wheeled base (mecanum or omniwheel) with wheel-speed dynamics and limits.

State: pose (x, y, theta) in the world frame and the wheel speeds w (n). Input: the commanded body twist
(v_bx, v_by, Omega) (a BaseCommand's, after the linear limit and the heading hold). In order:

1. inverse kinematics: w_raw = W (v_bx, v_by, Omega), all wheels scaled down together if one exceeds w_max
   (the direction of motion is kept): w_cmd = w_raw / max(1, max_i |w_raw,i| / w_max);
2. first-order wheel-speed dynamics (motor time constant tau): w' = (w_cmd - w) / tau;
3. forward kinematics: (v_bx, v_by, Omega) = W^+ w, and (x, y)' = R(theta) v_b, theta' = Omega.

Ports: input ``twist`` (3); outputs ``q`` (2), ``pose`` (3) and ``wheel_speeds`` (n). The geometry
(``model.wheel_geometry.WheelGeometry``) comes from ``model.mecanum`` or ``model.omni``.
"""

from __future__ import annotations

import pydrake.math as dmath
from pydrake.systems.framework import LeafSystem_

from ...model.wheel_geometry import WheelGeometry
from .._scalar import basic_vector, set_vector, template_system

__all__ = ["WheeledPlant", "WheeledPlant_"]


def _abs(v):
    return dmath.sqrt(v * v + 1e-30)


@template_system("WheeledPlant_")
def WheeledPlant_(T):
    class Impl(LeafSystem_[T]):
        """A holonomic base following a commanded body twist within its wheel limit:
        w' = (w_cmd(twist) - w) / tau, (x, y)' = R(theta) (W^+ w)_xy, theta' = (W^+ w)_Omega.

        Args:
            geometry: the WheelGeometry (kinematics, wheel limit, time constant).
            pose0: (x, y, theta) at t = 0; the wheels start at rest.
        Ports:
            input ``twist`` (3); outputs ``q`` (2), ``pose`` (3), ``wheel_speeds`` (n).
        """

        def _construct(self, geometry: WheelGeometry, pose0=(0.0, 0.0, 0.0)):
            self._geometry = geometry
            self._W = geometry.W
            self._Wp = geometry.W_plus
            n = geometry.n_wheels
            self.DeclareContinuousState(basic_vector(T, list(pose0) + [0.0] * n))
            self.DeclareVectorInputPort("twist", 3)
            state = {self.all_state_ticket()}
            self.DeclareVectorOutputPort("q", 2, self._calc_q, prerequisites_of_calc=state)
            self.DeclareVectorOutputPort("pose", 3, self._calc_pose, prerequisites_of_calc=state)
            self.DeclareVectorOutputPort("wheel_speeds", n, self._calc_wheels, prerequisites_of_calc=state)

        @property
        def geometry(self) -> WheelGeometry:
            return self._geometry

        def commanded_wheel_speeds(self, twist):
            """Step 1: the wheel-speed command for a body twist, within the wheel limit."""
            g = self._geometry
            w = [self._W[i, 0] * twist[0] + self._W[i, 1] * twist[1] + self._W[i, 2] * twist[2]
                 for i in range(g.n_wheels)]
            peak = w[0] * 0.0 + 1.0
            for wi in w:
                peak = dmath.max(peak, _abs(wi) / g.max_wheel_speed)
            return [wi / peak for wi in w]

        def DoCalcTimeDerivatives(self, context, derivatives):
            g = self._geometry
            x = context.get_continuous_state_vector().CopyToVector()
            theta, w = x[2], x[3:]
            w_cmd = self.commanded_wheel_speeds(self.get_input_port(0).Eval(context))
            n = g.n_wheels
            bx = sum(self._Wp[0, i] * w[i] for i in range(n))
            by = sum(self._Wp[1, i] * w[i] for i in range(n))
            om = sum(self._Wp[2, i] * w[i] for i in range(n))
            c, s = dmath.cos(theta), dmath.sin(theta)
            set_vector(
                derivatives.get_mutable_vector(),
                [c * bx - s * by, s * bx + c * by, om] + [(w_cmd[i] - w[i]) / g.time_constant for i in range(n)],
            )

        def _calc_q(self, context, output):
            x = context.get_continuous_state_vector().CopyToVector()
            set_vector(output, (x[0], x[1]))

        def _calc_pose(self, context, output):
            x = context.get_continuous_state_vector().CopyToVector()
            set_vector(output, (x[0], x[1], x[2]))

        def _calc_wheels(self, context, output):
            x = context.get_continuous_state_vector().CopyToVector()
            set_vector(output, x[3:])

    return Impl


WheeledPlant = WheeledPlant_[None]
