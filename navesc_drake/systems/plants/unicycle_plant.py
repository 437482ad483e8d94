"""UnicyclePlant: a differential-drive base (``model.unicycle``) with first-order wheel-speed dynamics and
the wheel limit, its sensor at ``sensor_offset`` ahead of the axle.

State: the axle's pose (x, y, theta) in the world frame and the wheel speeds (w_L, w_R). Input: the
commanded twist (v, Omega) (an OffsetPointController's). In order:

1. inverse kinematics: (w_L, w_R)_raw = ((v - Omega track / 2) / r, (v + Omega track / 2) / r), both
   scaled down together if one exceeds w_max (the turn ratio v / Omega kept):
   w_cmd = w_raw / max(1, max_i |w_raw,i| / w_max);
2. first-order wheel-speed dynamics (time constant tau): w' = (w_cmd - w) / tau; the wheels deliver
   sat(w), the state scaled as in 1. (the motor cannot pass its limit): the exact flow keeps |w| <= w_max,
   and sat removes the integrator's overshoot of it (below its accuracy) from the kinematics and the logs;
3. forward kinematics of the delivered sat(w): v = r (w_R + w_L) / 2, Omega = r (w_R - w_L) / track, and
   x' = v cos theta, y' = v sin theta, theta' = Omega.

Ports: input ``twist`` (2: v, Omega); outputs ``q`` (2: the sensor, (x, y) + s (cos theta, sin theta)),
``pose`` (3: the axle's x, y, theta; the footprint's centre) and ``wheel_speeds`` (2: w_L, w_R).
"""

from __future__ import annotations

import pydrake.math as dmath
from pydrake.systems.framework import LeafSystem_

from ...model.unicycle import DiffDrive, offset_point
from .._scalar import basic_vector, set_vector, template_system

__all__ = ["UnicyclePlant", "UnicyclePlant_"]


@template_system("UnicyclePlant_")
def UnicyclePlant_(T):
    class Impl(LeafSystem_[T]):
        """A differential drive following a commanded twist within its wheel limit:
        w' = (w_cmd(v, Omega) - w) / tau, (x, y)' = v(w) (cos theta, sin theta), theta' = Omega(w).

        Args:
            drive: the DiffDrive (wheel radius, track, limits, time constant).
            pose0: the axle's (x, y, theta) at t = 0; the wheels start at rest.
            sensor_offset: s, the sensor's distance ahead of the axle [m] (0: on the axle).
        Ports:
            input ``twist`` (2); outputs ``q`` (2), ``pose`` (3), ``wheel_speeds`` (2).
        """

        def _construct(self, drive: DiffDrive, pose0=(0.0, 0.0, 0.0), sensor_offset: float = 0.0):
            self._drive = drive
            self._sensor = float(sensor_offset)
            self.DeclareContinuousState(basic_vector(T, list(pose0) + [0.0, 0.0]))
            self.DeclareVectorInputPort("twist", 2)
            state = {self.all_state_ticket()}
            self.DeclareVectorOutputPort("q", 2, self._calc_q, prerequisites_of_calc=state)
            self.DeclareVectorOutputPort("pose", 3, self._calc_pose, prerequisites_of_calc=state)
            self.DeclareVectorOutputPort("wheel_speeds", 2, self._calc_wheels, prerequisites_of_calc=state)

        @property
        def drive(self) -> DiffDrive:
            return self._drive

        def commanded_wheel_speeds(self, twist):
            """Step 1: (w_L, w_R) for the twist (v, Omega), within the wheel limit."""
            return self._drive.saturated(*self._drive.wheel_speeds(twist[0], twist[1]))

        def DoCalcTimeDerivatives(self, context, derivatives):
            d = self._drive
            x = context.get_continuous_state_vector().CopyToVector()
            w_cmd = self.commanded_wheel_speeds(self.get_input_port(0).Eval(context))
            v, omega = d.twist(*d.saturated(x[3], x[4]))
            set_vector(derivatives.get_mutable_vector(),
                       [v * dmath.cos(x[2]), v * dmath.sin(x[2]), omega,
                        (w_cmd[0] - x[3]) / d.time_constant, (w_cmd[1] - x[4]) / d.time_constant])

        def _calc_q(self, context, output):
            x = context.get_continuous_state_vector().CopyToVector()
            set_vector(output, offset_point(x[0], x[1], x[2], self._sensor))

        def _calc_pose(self, context, output):
            x = context.get_continuous_state_vector().CopyToVector()
            set_vector(output, (x[0], x[1], x[2]))

        def _calc_wheels(self, context, output):
            x = context.get_continuous_state_vector().CopyToVector()
            set_vector(output, self._drive.saturated(x[3], x[4]))

    return Impl


UnicyclePlant = UnicyclePlant_[None]
