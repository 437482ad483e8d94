"""The paper's triple-omniwheel robot (Section V-C, Table III).

Wheel radius R = 0.03 m, centre to wheel L = 0.15 m, wheels 120 degrees apart (at angles a_i = 0, 120,
240 degrees around the centre), driving tangentially:

    w_i = (-sin(a_i) v_x + cos(a_i) v_y + L Omega) / R

and the inverse of that 3 x 3 map. The paper limits |v_x|, |v_y| <= 0.6 m/s and holds Omega = 0 (here by
heading feedback). The wheel-speed limit (30 rad/s), motor time constant (0.05 s) and heading gain are our
choices.
"""

from __future__ import annotations

import math

from .wheel_geometry import WheelGeometry

__all__ = ["RADIUS", "omni_geometry"]

WHEEL_RADIUS = 0.03  # m, the paper's Table III
CENTER_TO_WHEEL = 0.15  # m, the paper's Table III
RADIUS = 0.2  # m, our choice: the robot's radius for inflation and clearance


def omni_geometry(linear_limit: float = 0.6, time_constant: float = 0.05, heading_gain: float = 2.0,
                  max_wheel_speed: float = 30.0) -> WheelGeometry:
    """The omni robot's WheelGeometry; its linear limit applies to each axis."""
    R, L = WHEEL_RADIUS, CENTER_TO_WHEEL
    inverse = tuple(
        (-math.sin(a) / R, math.cos(a) / R, L / R) for a in (0.0, 2 * math.pi / 3, 4 * math.pi / 3)
    )
    return WheelGeometry("omni", R, inverse, max_wheel_speed, linear_limit, "axes", time_constant, heading_gain)

