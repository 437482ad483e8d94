"""WheeledPlant: a holonomic wheeled base (mecanum or omniwheel) with wheel-speed dynamics and limits.

State: pose (x, y, theta) in the world frame and the wheel speeds w (n). Input: the commanded world-frame
velocity v_cmd (2). In order:

1. linear limit: v_cmd scaled down to |v| <= v_max ("norm", the MPO-500's 0.8 m/s) or clipped per axis to
   |v_x|, |v_y| <= v_max ("axes", the omni robot's 0.6 m/s);
2. heading held by feedback: Omega_cmd = -k_theta (theta - theta_0);
3. inverse kinematics of the body twist (v_b = R(theta)^T v, Omega): w_cmd = W (v_bx, v_by, Omega), all
   wheels scaled down together if one exceeds w_max (the direction of motion is kept);
4. first-order wheel-speed dynamics (motor time constant tau): w' = (w_cmd - w) / tau;
5. forward kinematics: (v_bx, v_by, Omega) = W^+ w, and (x, y)' = R(theta) v_b, theta' = Omega.

Ports: input ``velocity`` (2); outputs ``q`` (2), ``pose`` (3) and ``wheel_speeds`` (n). The geometry
(``model.wheel_geometry.WheelGeometry``) comes from ``model.mecanum`` or ``model.omni``.
"""

from __future__ import annotations

import pydrake.math as dmath
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from ...model.wheel_geometry import WheelGeometry
from .._scalar import basic_vector, set_vector

__all__ = ["WheeledPlant", "WheeledPlant_"]


def _abs(v):
    return dmath.sqrt(v * v + 1e-30)


@TemplateSystem.define("WheeledPlant_")
def WheeledPlant_(T):
    class Impl(LeafSystem_[T]):
        """A holonomic base following a commanded world velocity within its limits:
        w' = (w_cmd(theta, v_cmd) - w) / tau, (x, y)' = R(theta) (W^+ w)_xy, theta' = (W^+ w)_Omega.

        Args:
            geometry: the WheelGeometry (kinematics, limits, time constant, heading gain).
            pose0: (x, y, theta) at t = 0; the wheels start at rest.
        Ports:
            input ``velocity`` (2); outputs ``q`` (2), ``pose`` (3), ``wheel_speeds`` (n).
        """

        def _construct(self, geometry: WheelGeometry, pose0=(0.0, 0.0, 0.0), converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._geometry = geometry
            self._pose0 = tuple(float(v) for v in pose0)
            self._W = geometry.W
            self._Wp = geometry.W_plus
            n = geometry.n_wheels
            self.DeclareContinuousState(basic_vector(T, self._pose0 + (0.0,) * n))
            self.DeclareVectorInputPort("velocity", 2)
            state = {self.all_state_ticket()}
            self.DeclareVectorOutputPort("q", 2, self._calc_q, prerequisites_of_calc=state)
            self.DeclareVectorOutputPort("pose", 3, self._calc_pose, prerequisites_of_calc=state)
            self.DeclareVectorOutputPort("wheel_speeds", n, self._calc_wheels, prerequisites_of_calc=state)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._geometry, other._pose0, converter=converter)

        @property
        def geometry(self) -> WheelGeometry:
            return self._geometry

        def commanded_wheel_speeds(self, theta, v):
            """Steps 1 to 3: the wheel-speed command for world velocity v at heading theta."""
            g = self._geometry
            vx, vy = v[0], v[1]
            if g.limit_kind == "norm":
                s = dmath.max(1.0, dmath.sqrt(vx * vx + vy * vy + 1e-30) / g.linear_limit)
                vx, vy = vx / s, vy / s
            else:
                vx = dmath.min(dmath.max(vx, -g.linear_limit), g.linear_limit)
                vy = dmath.min(dmath.max(vy, -g.linear_limit), g.linear_limit)
            c, s_ = dmath.cos(theta), dmath.sin(theta)
            bx, by = c * vx + s_ * vy, -s_ * vx + c * vy
            omega = -g.heading_gain * (theta - self._pose0[2])
            w = [self._W[i, 0] * bx + self._W[i, 1] * by + self._W[i, 2] * omega for i in range(g.n_wheels)]
            peak = w[0] * 0.0 + 1.0
            for wi in w:
                peak = dmath.max(peak, _abs(wi) / g.max_wheel_speed)
            return [wi / peak for wi in w]

        def DoCalcTimeDerivatives(self, context, derivatives):
            g = self._geometry
            x = context.get_continuous_state_vector().CopyToVector()
            theta, w = x[2], x[3:]
            w_cmd = self.commanded_wheel_speeds(theta, self.get_input_port(0).Eval(context))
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
