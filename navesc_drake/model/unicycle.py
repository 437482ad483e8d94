"""A differential-drive (unicycle) base: kinematics, its wheel limit, and the offset-point feedback
linearisation that lets the paper's holonomic ESC loop drive it. Scalar-generic (float, AutoDiffXd,
Expression) where a system evaluates it.

Kinematics of the axle centre (x, y) at heading theta, wheels of radius r a track apart (left, right):

    x' = v cos theta,   y' = v sin theta,   theta' = Omega,
    v = r (w_R + w_L) / 2,   Omega = r (w_R - w_L) / track,
    w_L = (v - Omega track / 2) / r,   w_R = (v + Omega track / 2) / r.

Constant wheel speeds drive the axle on a circle of radius (track / 2) (w_R + w_L) / (w_R - w_L).

The wheel limit is the one the linear and the angular limits imply: w_max = min(v_max / r,
Omega_max track / (2 r)), so that every pair of wheel speeds within it keeps |v| <= v_max and
|Omega| <= Omega_max. A command beyond it is scaled down on both wheels together,
w -> w / max(1, max(|w_L|, |w_R|) / w_max): the ratio v / Omega (the turn radius) is kept.

The offset point b = (x, y) + b (cos theta, sin theta) ahead of the axle moves as
b' = [[cos theta, -b sin theta], [sin theta, b cos theta]] (v, Omega), a matrix invertible for b != 0;
for a desired b' = u the unicycle is commanded with

    (v, Omega) = (cos theta u_x + sin theta u_y, (-sin theta u_x + cos theta u_y) / b),

and b' = u exactly (without wheel lag or saturation). The tracking law is
u = v_ref + k (q_ref - b): b follows the ESC's probe reference as a holonomic point does.

Defaults: the ROBOTIS TurtleBot3 Burger, from its published specification (ROBOTIS e-Manual,
"TurtleBot3 Specifications"): wheel radius 33 mm, track 160 mm, at most 0.22 m/s and 2.84 rad/s;
the footprint radius 0.105 m of its navigation configuration (turtlebot3_navigation2 burger.yaml,
robot_radius).
"""

from __future__ import annotations

import dataclasses
import math

import pydrake.math as dmath

from .wheel_geometry import WheelGeometry

__all__ = ["DiffDrive", "MAX_SPEED", "MAX_TURN_RATE", "RADIUS", "TRACK", "WHEEL_RADIUS", "circle_radius",
           "offset_point", "offset_point_twist", "start_pose"]

WHEEL_RADIUS = 0.033  # m, TurtleBot3 Burger spec: wheel radius 33 mm
TRACK = 0.160  # m, TurtleBot3 Burger spec: distance between the wheels 160 mm
MAX_SPEED = 0.22  # m/s, TurtleBot3 Burger spec: maximum translational velocity
MAX_TURN_RATE = 2.84  # rad/s, TurtleBot3 Burger spec: maximum rotational velocity (162.72 deg/s)
RADIUS = 0.105  # m, TurtleBot3 Burger navigation configuration: robot_radius 0.105 m


def _abs(v):
    return dmath.sqrt(v * v + 1e-30)


@dataclasses.dataclass(frozen=True)
class DiffDrive:
    """A differential-drive base: wheel radius r [m], ``track`` [m], the linear and angular limits
    [m/s, rad/s] and the wheels' first-order time constant [s]."""

    wheel_radius: float = WHEEL_RADIUS
    track: float = TRACK
    max_speed: float = MAX_SPEED
    max_turn_rate: float = MAX_TURN_RATE
    time_constant: float = 0.05  # s, our choice: the wheel motors' first-order lag, as the other bases'

    @property
    def max_wheel_speed(self) -> float:
        """w_max = min(v_max / r, Omega_max track / (2 r)) [rad/s] (6.67 rad/s for the Burger: its linear
        limit binds; both wheels at w_max turn it at 2 r w_max / track = 2.75 rad/s <= 2.84)."""
        r = self.wheel_radius
        return min(self.max_speed / r, self.max_turn_rate * self.track / (2.0 * r))

    def wheel_speeds(self, v, omega) -> tuple:
        """(w_L, w_R) for the twist (v, Omega)."""
        r, half = self.wheel_radius, self.track / 2.0
        return (v - half * omega) / r, (v + half * omega) / r

    def twist(self, w_left, w_right) -> tuple:
        """(v, Omega) of the wheel speeds."""
        r = self.wheel_radius
        return r * (w_right + w_left) / 2.0, r * (w_right - w_left) / self.track

    def saturated(self, w_left, w_right) -> tuple:
        """Both wheels scaled down together to within w_max (the turn ratio kept)."""
        peak = dmath.max(dmath.max(1.0, _abs(w_left) / self.max_wheel_speed), _abs(w_right) / self.max_wheel_speed)
        return w_left / peak, w_right / peak

    def wheel_geometry(self) -> WheelGeometry:
        """The base as a WheelGeometry (wheels left, right; no lateral motion, W^+ maps it to 0), for what
        the wheeled bases share: their limits, world velocity and summary."""
        r, half = self.wheel_radius, self.track / 2.0
        inverse = ((1.0 / r, 0.0, -half / r), (1.0 / r, 0.0, half / r))
        return WheelGeometry("unicycle", r, inverse, self.max_wheel_speed, self.max_speed, "norm",
                             self.time_constant, 0.0, turn_limit=self.max_turn_rate)


def circle_radius(track: float, w_left: float, w_right: float) -> float:
    """The radius (track / 2) (w_R + w_L) / (w_R - w_L) of the axle's circle at constant wheel speeds
    (signed: positive turning left; infinite for w_R = w_L)."""
    if w_right == w_left:
        return math.inf
    return track / 2.0 * (w_right + w_left) / (w_right - w_left)


def offset_point(x, y, theta, b) -> tuple:
    """The point b ahead of the axle: (x + b cos theta, y + b sin theta)."""
    return x + b * dmath.cos(theta), y + b * dmath.sin(theta)


def offset_point_twist(theta, u_x, u_y, b) -> tuple:
    """(v, Omega) = (cos theta u_x + sin theta u_y, (-sin theta u_x + cos theta u_y) / b): the twist that
    moves the point b ahead of the axle at the velocity u."""
    c, s = dmath.cos(theta), dmath.sin(theta)
    return c * u_x + s * u_y, (-s * u_x + c * u_y) / b


def start_pose(q0, heading: float, b: float) -> tuple:
    """(x, y, theta) at t = 0 of a unicycle whose point b ahead of the axle starts at q0."""
    return (float(q0[0]) - b * math.cos(heading), float(q0[1]) - b * math.sin(heading), float(heading))
