"""The robot variants' builders: for each ``config.robots`` type, the plant (and its controller) that
follows the ESC's probe reference. One registration per robot in ``ROBOT_BUILDERS``; an unregistered
robot type is an error, never a silent fallback."""

from __future__ import annotations

import dataclasses
import math

from pydrake.systems.framework import DiagramBuilder

import numpy as np
from pydrake.examples import QuadrotorPlant
from pydrake.systems.controllers import LinearQuadraticRegulator
from pydrake.systems.primitives import Linearize

from ..config.robots import Mecanum, Omni, Particle, Quadrotor, Unicycle
from ..config.variants import register_variant
from ..systems.plants.base_command import BaseCommand
from ..systems.plants.offset_point_controller import OffsetPointController
from ..systems.plants.particle_plant import ParticlePlant
from ..systems.plants.quadrotor import QuadrotorPosition, QuadrotorTracker
from ..systems.plants.tracking_controller import TrackingController
from ..systems.plants.unicycle_plant import UnicyclePlant
from ..systems.plants.wheeled_plant import WheeledPlant
from .names import Port, System, registered

__all__ = ["MOTIONS", "Motion", "Plant", "ROBOT_BUILDERS", "add_plant", "motion", "register_robot"]


@dataclasses.dataclass
class Plant:
    """Handles of an added plant: its systems and the ports the loop and the loggers read. ``q`` is where
    the robot measures (the sensor); ``pose`` (for a wheeled robot) places its footprint."""

    plant: object
    q: object  # OutputPort: the robot's position
    tracker: object = None  # the TrackingController of a wheeled robot
    pose: object = None  # OutputPort (x, y, theta), wheeled robots only: the footprint's centre and heading
    wheel_speeds: object = None  # OutputPort, wheeled robots only
    command: object = None  # the BaseCommand of a wheeled robot
    extras: tuple = ()  # systems that belong with the plant (the compiled path groups them with it)
    attitude: object = None  # OutputPort (roll, pitch, yaw), the quadrotor only


def _add_particle(builder: DiagramBuilder, robot, integrator, q0, prefix: str) -> Plant:
    plant = builder.AddNamedSystem(prefix + System.PARTICLE, ParticlePlant(q0))
    builder.Connect(integrator.GetOutputPort(Port.REFERENCE_VELOCITY), plant.GetInputPort(Port.VELOCITY))
    return Plant(plant, plant.GetOutputPort(Port.Q))


def _add_wheeled(builder: DiagramBuilder, robot, integrator, q0, prefix: str) -> Plant:
    heading = math.radians(robot.heading_deg)
    geometry = robot.geometry()
    plant = builder.AddNamedSystem(prefix + robot.name, WheeledPlant(geometry, tuple(q0) + (heading,)))
    tracker = builder.AddNamedSystem(prefix + System.TRACKING_CONTROLLER, TrackingController(robot.tracking_gain))
    command = builder.AddNamedSystem(prefix + System.BASE_COMMAND, BaseCommand(geometry, heading))
    builder.Connect(integrator.GetOutputPort(Port.REFERENCE), tracker.GetInputPort(Port.REFERENCE))
    builder.Connect(integrator.GetOutputPort(Port.REFERENCE_VELOCITY), tracker.GetInputPort(Port.REFERENCE_VELOCITY))
    builder.Connect(plant.GetOutputPort(Port.Q), tracker.GetInputPort(Port.Q))
    builder.Connect(tracker.GetOutputPort(Port.VELOCITY), command.GetInputPort(Port.VELOCITY))
    builder.Connect(plant.GetOutputPort(Port.POSE), command.GetInputPort(Port.POSE))
    builder.Connect(command.GetOutputPort(Port.TWIST), plant.GetInputPort(Port.TWIST))
    return Plant(plant, plant.GetOutputPort(Port.Q), tracker, plant.GetOutputPort(Port.POSE),
                 plant.GetOutputPort(Port.WHEEL_SPEEDS), command)


def quadrotor_lqr(plant, robot) -> tuple[np.ndarray, float]:
    """(K, u_hover): the LQR gain of ``plant`` linearised at hover with ``robot``'s weights, and each rotor's
    hover thrust m g / 4."""
    context = plant.CreateDefaultContext()
    u_hover = plant.m() * plant.g() / 4.0
    plant.get_input_port(0).FixValue(context, np.full(4, u_hover))
    linear = Linearize(plant, context)
    Q = np.diag([robot.position_weight] * 3 + [robot.attitude_weight] * 3 + [robot.velocity_weight] * 3
                + [robot.rate_weight] * 3)
    K, _ = LinearQuadraticRegulator(linear.A(), linear.B(), Q, robot.thrust_weight * np.eye(4))
    return K, u_hover


def _add_quadrotor(builder: DiagramBuilder, robot, integrator, q0, prefix: str) -> Plant:
    plant = builder.AddNamedSystem(prefix + robot.name, QuadrotorPlant())
    K, u_hover = quadrotor_lqr(plant, robot)
    tracker = builder.AddNamedSystem(prefix + System.TRACKING_CONTROLLER,
                                     QuadrotorTracker(K, u_hover, robot.max_thrust, tuple(q0)))
    position = builder.AddNamedSystem(prefix + System.QUADROTOR_POSITION, QuadrotorPosition(tuple(q0)))
    builder.Connect(integrator.GetOutputPort(Port.REFERENCE), tracker.GetInputPort(Port.REFERENCE))
    builder.Connect(integrator.GetOutputPort(Port.REFERENCE_VELOCITY), tracker.GetInputPort(Port.REFERENCE_VELOCITY))
    builder.Connect(plant.get_output_port(0), tracker.GetInputPort(Port.STATE))
    builder.Connect(tracker.GetOutputPort(Port.THRUSTS), plant.get_input_port(0))
    builder.Connect(plant.get_output_port(0), position.GetInputPort(Port.STATE))
    return Plant(plant, position.GetOutputPort(Port.Q), tracker, extras=(position,),
                 attitude=position.GetOutputPort(Port.ATTITUDE))


ROBOT_BUILDERS = {Particle: _add_particle, Mecanum: _add_wheeled, Omni: _add_wheeled, Quadrotor: _add_quadrotor}


@dataclasses.dataclass(frozen=True)
class Motion:
    """Where a run's position lives in the continuous state, for a bound on its speed between step ends:
    the first two state components of the system ``leaf`` move as the footprint's centre does (q, or a
    wheeled robot's pose: a unicycle's axle), less a motion of speed at most
    ``extra_speed`` that is no state (the probe loop's dither: q = p_hat + alpha z(omega t), |d(alpha z)/dt|
    = alpha omega); with ``heading`` the third component is the heading theta. ``limits``: (speed, turn
    rate) the robot cannot exceed (a wheeled base, every wheel within its limit), or None where the
    speed is bounded from the path itself."""

    leaf: str
    heading: bool = False
    extra_speed: float = 0.0
    limits: tuple[float, float] | None = None
    dimension: int = 2  # the position's components (3 in space)
    from_start: bool = False  # the state holds the position less q(0) (Drake's quadrotor starts at its origin)
    extra_acceleration: float = 0.0  # the bound on |q''| of the motion that is no state (alpha omega^2 in the plane)


def _particle_motion(robot, esc, probe_loop: bool, prefix: str = "", dimension: int = 2) -> Motion:
    if probe_loop:  # the probe loop has no plant: q = p_hat + alpha z(omega t) exactly
        return Motion(prefix + System.DEMODULATOR_INTEGRATOR, False, esc.max_perturbation_speed(dimension),
                      dimension=dimension, extra_acceleration=esc.max_perturbation_acceleration(dimension))
    return Motion(prefix + System.PARTICLE, dimension=dimension)


def _wheeled_motion(robot, esc, probe_loop: bool, prefix: str = "", dimension: int = 2) -> Motion:
    return Motion(prefix + robot.name, True, 0.0, robot.geometry().speed_limits())


def _quadrotor_motion(robot, esc, probe_loop: bool, prefix: str = "", dimension: int = 3) -> Motion:
    return Motion(prefix + robot.name, dimension=3, from_start=True)


MOTIONS = {Particle: _particle_motion, Mecanum: _wheeled_motion, Omni: _wheeled_motion, Quadrotor: _quadrotor_motion}


def _add_unicycle(builder: DiagramBuilder, robot, integrator, q0, prefix: str) -> Plant:
    """The UnicyclePlant, its axle behind q0 so that the steered point starts on the reference, driven by
    an OffsetPointController on that point; the sensor (``q``) where the spec puts it. A loop that
    commands the twist itself (its ``twist`` output) drives the plant directly, the axle at q0."""
    if integrator.HasOutputPort(Port.TWIST):
        pose0 = (float(q0[0]), float(q0[1]), math.radians(robot.heading_deg))
        plant = builder.AddNamedSystem(prefix + robot.name, UnicyclePlant(robot.drive(), pose0, robot.sensor_offset))
        builder.Connect(integrator.GetOutputPort(Port.TWIST), plant.GetInputPort(Port.TWIST))
        return Plant(plant, plant.GetOutputPort(Port.Q), None, plant.GetOutputPort(Port.POSE),
                     plant.GetOutputPort(Port.WHEEL_SPEEDS))
    plant = builder.AddNamedSystem(prefix + robot.name,
                                   UnicyclePlant(robot.drive(), robot.start_pose(q0), robot.sensor_offset))
    tracker = builder.AddNamedSystem(prefix + System.TRACKING_CONTROLLER,
                                     OffsetPointController(robot.tracking_gain, robot.offset))
    builder.Connect(integrator.GetOutputPort(Port.REFERENCE), tracker.GetInputPort(Port.REFERENCE))
    builder.Connect(integrator.GetOutputPort(Port.REFERENCE_VELOCITY), tracker.GetInputPort(Port.REFERENCE_VELOCITY))
    builder.Connect(plant.GetOutputPort(Port.POSE), tracker.GetInputPort(Port.POSE))
    builder.Connect(tracker.GetOutputPort(Port.TWIST), plant.GetInputPort(Port.TWIST))
    return Plant(plant, plant.GetOutputPort(Port.Q), tracker, plant.GetOutputPort(Port.POSE),
                 plant.GetOutputPort(Port.WHEEL_SPEEDS))


def register_robot(spec: type, add, moving) -> type:
    """Register the robot ``spec`` (a dataclass with ``name``, ``footprint``, ``anti_windup`` and
    ``geometry()``): its YAML tag ``!{spec.__name__}`` in ``robot``, its builder ``add(builder, robot,
    integrator, q0, prefix) -> Plant`` and ``moving(robot, esc, probe_loop, prefix) -> Motion``. Returns
    ``spec``."""
    register_variant("robot", spec)
    ROBOT_BUILDERS[spec] = add
    MOTIONS[spec] = moving
    return spec


register_robot(Unicycle, _add_unicycle, _wheeled_motion)


def motion(robot, esc, probe_loop: bool = False, prefix: str = "", dimension: int = 2) -> Motion:
    """The Motion of ``robot``'s position in a Diagram built by ``add_plant`` (or, with ``probe_loop``, in
    the probe loop of the velocity-actuated particle, which has no plant), in a world of ``dimension``."""
    make = registered(MOTIONS, robot, "motion for robot")
    if dimension == 2:
        return make(robot, esc, probe_loop, prefix)
    return make(robot, esc, probe_loop, prefix, dimension=dimension)


def add_plant(builder: DiagramBuilder, robot, integrator, q0, prefix: str = "") -> Plant:
    """Add the plant of ``robot`` (a ``config.robots`` spec), driven by the integrator's reference.

    Args:
        builder: the DiagramBuilder.
        robot: Particle, Mecanum or Omni.
        integrator: the ESC's demodulator-integrator (its ``reference`` and ``reference_velocity``).
        q0: the robot's initial position.
        prefix: prepended to the system names.
    Returns:
        The Plant handles.
    """
    return registered(ROBOT_BUILDERS, robot, "builder for robot")(builder, robot, integrator, q0, prefix)
