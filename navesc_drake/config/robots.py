"""Robot models as YAML variants of ``robot``: ``!Particle {}`` (the velocity-actuated probe itself),
``!Mecanum {...}`` (the MPO-500), ``!Omni {...}`` (the triple-omniwheel robot), ``!Unicycle {...}`` (a
differential drive, the TurtleBot3 Burger) and ``!Quadrotor {...}`` (Drake's). A holonomic robot follows
the probe reference with v = v_ref + tracking_gain (q_ref - q) within its limits; ``geometry()`` gives its
kinematics. The unicycle steers a point ahead of its axle onto the same reference (``model.unicycle``).
A new robot is a spec and one ``wiring.robots.register_robot`` call."""


import dataclasses
import math
import typing

from ..model.footprint import Circle, Point, Rectangle
from ..model.mecanum import LENGTH, WIDTH, mecanum_geometry
from ..model import unicycle
from ..model.omni import RADIUS, omni_geometry
from ..model.wheel_geometry import WheelGeometry
from .rules import FINITE, POSITIVE, Rules, rule

__all__ = ["FootprintSpec", "Mecanum", "Omni", "Particle", "Quadrotor", "RobotSpec", "Unicycle"]

FootprintSpec = typing.Union[Point, Circle, Rectangle]


@dataclasses.dataclass
class Particle:
    """The velocity-actuated point of the paper's Section IV: q' = u, so q = p_hat + alpha z exactly."""

    name = "particle"
    footprint = Point()
    anti_windup = False
    follows_reference = True  # q' = u sits on its reference q = p_hat + alpha z exactly (the probe loop)

    def geometry(self) -> None:
        """The robot's WheelGeometry (None for the particle)."""
        return None


def _footprint_problems(name, fp) -> list[tuple[str, str]]:
    """The rule of a footprint: each size of a !Circle or a !Rectangle from 1e-6 to 1e2 m, named ``name.size``."""
    sizes = {Circle: ("radius",), Rectangle: ("length", "width")}.get(type(fp), ())
    return [(f"{name}.{n}", f"must be from 1e-6 to 1e2 m, got {getattr(fp, n):g}") for n in sizes
            if not (math.isfinite(getattr(fp, n)) and 1e-6 <= getattr(fp, n) <= 1e2)]


_GAIN = rule(lambda v: math.isfinite(v) and v >= 0, "must be >= 0 (0: feed-forward only), got {v:g}")


@dataclasses.dataclass
class _Wheeled(Rules):
    """What the wheeled specs share (a base, not a variant: no variant inherits from another, since the
    YAML union matches variants by type). A wheeled robot follows the probe reference with
    v = v_ref + tracking_gain (q_ref - q) (tracking_gain 0: feed-forward only, as a ROS node that publishes
    the ESC's velocity as cmd_vel, with no position loop); ``linear_limit`` [m/s] is the model's own (norm
    or per axis);
    ``time_constant`` [s] the wheels' first-order lag; ``heading_deg`` the heading held. ``anti_windup``:
    cap the ESC centre's speed |p_hat'| at the linear limit, so the integrator does not run away from a
    robot that cannot follow."""

    tracking_gain: float = 4.0
    linear_limit: float = 0.8
    time_constant: float = 0.05
    heading_deg: float = 0.0
    anti_windup: bool = True
    footprint: FootprintSpec = dataclasses.field(default_factory=Point)
    RULES = ((("linear_limit", "time_constant"), POSITIVE), (("tracking_gain",), _GAIN), (("heading_deg",), FINITE),
             (("footprint",), _footprint_problems))

    def geometry(self) -> WheelGeometry:
        """The robot's WheelGeometry (None for the particle)."""
        raise NotImplementedError


@dataclasses.dataclass
class Mecanum(_Wheeled):
    """The Neobotix MPO-500: four mecanum wheels, its linear limit (0.8 m/s) on the norm of the velocity."""

    name = "mecanum"
    footprint: FootprintSpec = dataclasses.field(default_factory=lambda: Rectangle(LENGTH, WIDTH))

    def geometry(self) -> WheelGeometry:
        """The robot's WheelGeometry (None for the particle)."""
        return mecanum_geometry(linear_limit=self.linear_limit, time_constant=self.time_constant)


@dataclasses.dataclass
class Omni(_Wheeled):
    """The triple-omniwheel robot: its linear limit (0.6 m/s) on each axis."""

    name = "omni"
    linear_limit: float = 0.6
    footprint: FootprintSpec = dataclasses.field(default_factory=lambda: Circle(RADIUS))

    def geometry(self) -> WheelGeometry:
        """The robot's WheelGeometry (None for the particle)."""
        return omni_geometry(linear_limit=self.linear_limit, time_constant=self.time_constant)


ARM_LENGTH = 0.15  # Drake's QuadrotorPlant: L = 0.15 m from the centre to each rotor


@dataclasses.dataclass
class Quadrotor(Rules):
    """Drake's own QuadrotorPlant (m = 0.775 kg, arm 0.15 m), in space: an LQR about hover tracks the ESC's
    reference and its velocity, each rotor's thrust within [0, ``max_thrust``]. The weights are the LQR's
    Q on position, attitude, velocity and angular rate, and R on the thrusts; the footprint is the ball of
    the arm's length."""

    name = "quadrotor"
    DIMENSION = 3
    anti_windup: bool = True  # cap the ESC centre's speed at max_speed, so that its reference stays flyable
    max_speed: float = 0.5  # our choice [m/s]
    max_thrust: float = 4.0  # our choice [N]: about twice the hover thrust m g / 4 = 1.9 N
    position_weight: float = 100.0  # our choice: with the others, a dither of 0.2 m at 2 rad/s is followed
    attitude_weight: float = 1.0  # with |G| = 1.22 and 6 degrees of lag, thrusts within 1.5-3.8 N
    velocity_weight: float = 1.0  # our choice
    rate_weight: float = 0.1  # our choice
    thrust_weight: float = 1.0  # our choice
    footprint: FootprintSpec = dataclasses.field(default_factory=lambda: Circle(ARM_LENGTH))
    RULES = ((("max_speed", "max_thrust", "position_weight", "attitude_weight", "velocity_weight", "rate_weight",
               "thrust_weight"), POSITIVE), (("footprint",), _footprint_problems))

    def geometry(self) -> None:
        """The robot's WheelGeometry (None: no wheels)."""
        return None


@dataclasses.dataclass
class Unicycle(Rules):
    """A differential-drive base (the TurtleBot3 Burger by default): wheels of ``wheel_radius`` a ``track``
    apart, at most ``max_speed`` and ``max_turn_rate`` (the wheel limit both imply), the wheels' first-order
    lag ``time_constant``. The paper's holonomic loop drives the point ``offset`` ahead of the axle onto its
    reference, u = v_ref + tracking_gain (q_ref - q_b), by feedback linearisation; the sensor sits
    ``sensor_offset`` ahead of the axle (0: on it); the footprint is centred on the axle. ``heading_deg``:
    the heading at t = 0, when the point ``offset`` ahead starts on the reference. ``anti_windup``: cap the
    ESC centre's speed at ``max_speed``. Planar only."""

    name = "unicycle"
    wheel_radius: float = unicycle.WHEEL_RADIUS  # TurtleBot3 Burger spec: 33 mm
    track: float = unicycle.TRACK  # TurtleBot3 Burger spec: 160 mm between the wheels
    max_speed: float = unicycle.MAX_SPEED  # TurtleBot3 Burger spec: 0.22 m/s
    max_turn_rate: float = unicycle.MAX_TURN_RATE  # TurtleBot3 Burger spec: 2.84 rad/s
    time_constant: float = 0.05  # our choice [s]: the wheel motors' lag, as the holonomic bases'
    offset: float = 0.08  # our choice [m]: |u| = 0.22 m/s sideways turns it at 0.22 / 0.08 = 2.75 rad/s, its wheel limit's
    sensor_offset: float = 0.08  # our choice [m]: the sensor on the steered point, so the ESC measures where it steers
    tracking_gain: float = 4.0  # our choice [1/s]: as the holonomic bases'
    heading_deg: float = 0.0  # our choice: along the dither's velocity at t = 0, alpha omega (1, 0)
    anti_windup: bool = True  # our choice: the ESC centre no faster than max_speed
    footprint: FootprintSpec = dataclasses.field(default_factory=lambda: Circle(unicycle.RADIUS))  # TurtleBot3 navigation: robot_radius 0.105 m
    RULES = ((("wheel_radius", "track", "max_speed", "max_turn_rate", "time_constant"), POSITIVE),
             (("offset",), rule(lambda v: math.isfinite(v) and 1e-3 <= v <= 10.0, "must be from 1e-3 to 10 m ahead of "
                                "the axle (feedback linearisation divides by it), got {v:g}")),
             (("sensor_offset",), rule(lambda v: math.isfinite(v) and abs(v) <= 10.0,
                                       "must be within 10 m of the axle, got {v:g}")),
             (("tracking_gain",), _GAIN), (("heading_deg",), FINITE),
             (("footprint",), rule(lambda fp: not isinstance(fp, Point), "a unicycle's footprint has extent about "
                                   "its axle (its sensor is elsewhere): !Circle {{radius}} or "
                                   "!Rectangle {{length, width}}")),
             (("footprint",), _footprint_problems))

    def drive(self) -> unicycle.DiffDrive:
        """The model's DiffDrive."""
        return unicycle.DiffDrive(self.wheel_radius, self.track, self.max_speed, self.max_turn_rate,
                                  self.time_constant)

    def geometry(self) -> WheelGeometry:
        """The robot's WheelGeometry (two wheels, no lateral motion: its limits and summary)."""
        return self.drive().wheel_geometry()

    def start_pose(self, q0) -> tuple:
        """The axle's (x, y, theta) at t = 0: the point ``offset`` ahead of it on q0."""
        return unicycle.start_pose(q0, math.radians(self.heading_deg), self.offset)


RobotSpec = typing.Union[Particle, Mecanum, Omni, Quadrotor, Unicycle]
