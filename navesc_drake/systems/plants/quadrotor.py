"""The quadrotor's tracking controller and its position, around Drake's own ``QuadrotorPlant``.

Drake's plant integrates the state x = (position, roll-pitch-yaw, their rates) from rest at the origin;
these systems place it at q0 (the dynamics do not depend on where it is), so that a run starts on the ESC's
reference without touching the plant:

    q = x_pos + q0,   attitude = (roll, pitch, yaw) = x[3:6]             (QuadrotorPosition)
    u = clip(u_hover + K (x_ref - x), 0, u_max),   x_ref = (q_ref - q0, 0, v_ref, 0)   (QuadrotorTracker)

with K the LQR gain of the plant linearised at hover (``wiring.robots``), u the four rotor thrusts, and
u_hover = m g / 4 each.

Ports: QuadrotorTracker inputs ``reference`` (3), ``reference_velocity`` (3), ``state`` (12), output
``thrusts`` (4); QuadrotorPosition input ``state`` (12), outputs ``q`` (3) and ``attitude`` (3: roll, pitch, yaw
[rad], Drake's space-fixed X-Y-Z roll-pitch-yaw, ``pydrake.math.RollPitchYaw``).
"""

from __future__ import annotations

import numpy as np
import pydrake.math as dmath
from pydrake.systems.framework import LeafSystem_

from .._scalar import set_vector, template_system

__all__ = ["QuadrotorPosition", "QuadrotorPosition_", "QuadrotorTracker", "QuadrotorTracker_"]


@template_system("QuadrotorTracker_")
def QuadrotorTracker_(T):
    class Impl(LeafSystem_[T]):
        """u = clip(u_hover + K (x_ref - x), 0, u_max), x_ref = (q_ref - q0, 0, v_ref, 0).

        Args:
            K: the 4 x 12 feedback gain.
            u_hover: each rotor's thrust at hover [N].
            max_thrust: each rotor's largest thrust [N].
            q0: where the plant's origin is in the world.
        Ports:
            inputs ``reference`` (3), ``reference_velocity`` (3), ``state`` (12); output ``thrusts`` (4).
        """

        def _construct(self, K, u_hover: float, max_thrust: float, q0=(0.0, 0.0, 0.0)):
            self._args = (np.asarray(K, dtype=float), float(u_hover), float(max_thrust), tuple(float(v) for v in q0))
            self.DeclareVectorInputPort("reference", 3)
            self.DeclareVectorInputPort("reference_velocity", 3)
            self.DeclareVectorInputPort("state", 12)
            self.DeclareVectorOutputPort("thrusts", 4, self._calc)

        def _calc(self, context, output):
            K, u_hover, u_max, q0 = self._args
            r = self.get_input_port(0).Eval(context)
            v = self.get_input_port(1).Eval(context)
            x = self.get_input_port(2).Eval(context)
            error = [r[i] - q0[i] - x[i] for i in range(3)] + [-x[i] for i in range(3, 6)] + \
                [v[i] - x[6 + i] for i in range(3)] + [-x[i] for i in range(9, 12)]
            thrusts = []
            for row in K:
                u = u_hover
                for k, e in zip(row, error):
                    if k != 0.0:
                        u = u + k * e
                thrusts.append(dmath.min(dmath.max(u, 0.0), u_max))
            set_vector(output, thrusts)

    return Impl


@template_system("QuadrotorPosition_")
def QuadrotorPosition_(T):
    class Impl(LeafSystem_[T]):
        """q = x_pos + q0, and the attitude (roll, pitch, yaw) = x[3:6] passed through.

        Args:
            q0: where the plant's origin is in the world.
        Ports:
            input ``state`` (12); outputs ``q`` (3) and ``attitude`` (3).
        """

        def _construct(self, q0=(0.0, 0.0, 0.0)):
            self._q0 = tuple(float(v) for v in q0)
            self.DeclareVectorInputPort("state", 12)
            self.DeclareVectorOutputPort("q", 3, self._calc)
            self.DeclareVectorOutputPort("attitude", 3, self._attitude)

        def _calc(self, context, output):
            x = self.get_input_port(0).Eval(context)
            set_vector(output, [x[i] + self._q0[i] for i in range(3)])

        def _attitude(self, context, output):
            x = self.get_input_port(0).Eval(context)
            set_vector(output, [x[i] for i in range(3, 6)])

    return Impl


QuadrotorTracker = QuadrotorTracker_[None]
QuadrotorPosition = QuadrotorPosition_[None]
