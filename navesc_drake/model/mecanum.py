"""The four-mecanum-wheel Neobotix MPO-500 of the paper's Gazebo runs (Section V-B).

Geometry from Neobotix's published MPO-500 data ("MPO-500 Mechanical Properties", neobotix-docs.de):
wheel diameter 254 mm (R = 0.127 m), platform centre to wheel axes 250 mm (half wheelbase l_x = 0.25 m),
track width 548 mm (half track l_y = 0.274 m), maximum speed 0.9 m/s (the paper limits it to 0.8 m/s),
motor 1800 rpm at battery voltage through a 25:1 gear: w_max = 1800 / 25 rpm = 7.54 rad/s per wheel.

Standard mecanum kinematics (rollers at 45 degrees, wheels 1 front-left, 2 front-right, 3 rear-left,
4 rear-right), with l = l_x + l_y:

    w1 = (v_x - v_y - l Omega) / R      w2 = (v_x + v_y + l Omega) / R
    w3 = (v_x + v_y - l Omega) / R      w4 = (v_x - v_y + l Omega) / R

and its inverse v_x = R (w1 + w2 + w3 + w4) / 4, v_y = R (-w1 + w2 + w3 - w4) / 4,
Omega = R (-w1 + w2 - w3 + w4) / (4 l). The motor time constant (0.05 s) and heading gain are our choices.
"""

from __future__ import annotations

import math

from .wheel_geometry import WheelGeometry

__all__ = ["LENGTH", "WIDTH", "mecanum_geometry"]

WHEEL_RADIUS = 0.127  # m, Neobotix: wheel diameter 254 mm
HALF_WHEELBASE = 0.25  # m, Neobotix: platform centre to wheel axes
HALF_TRACK = 0.274  # m, Neobotix: track width 548 mm
MAX_WHEEL_SPEED = 1800.0 / 25.0 * 2.0 * math.pi / 60.0  # rad/s, Neobotix: 1800 rpm motor, 25:1 gear
LENGTH, WIDTH = 0.986, 0.662  # m, the paper's Table II (Neobotix: 988 x 662)


def mecanum_geometry(linear_limit: float = 0.8, time_constant: float = 0.05, heading_gain: float = 2.0,
                     wheel_radius: float = WHEEL_RADIUS, half_wheelbase: float = HALF_WHEELBASE,
                     half_track: float = HALF_TRACK, max_wheel_speed: float = MAX_WHEEL_SPEED) -> WheelGeometry:
    """The MPO-500's WheelGeometry; its linear limit applies to the norm of the velocity."""
    R, l = wheel_radius, half_wheelbase + half_track
    inverse = (
        (1.0 / R, -1.0 / R, -l / R),
        (1.0 / R, 1.0 / R, l / R),
        (1.0 / R, 1.0 / R, -l / R),
        (1.0 / R, -1.0 / R, l / R),
    )
    return WheelGeometry("mecanum", R, inverse, max_wheel_speed, linear_limit, "norm", time_constant, heading_gain)

