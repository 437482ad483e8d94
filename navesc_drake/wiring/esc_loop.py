"""Wiring: the paper's Fig. ES_NV as a Drake Diagram. The systems know nothing of each other; this is
where they meet.

    plant --q--> SourceSensor --f0--> NavigationFunction --y--> HighPassFilter --e-->
    DemodulatorIntegrator --reference, reference_velocity--> plant

The sensor reads at the plant's actual position q; NavigationFunction also reads q (for beta(q)). With
``with_plant=False`` the probe is placed at the reference p_hat + alpha z directly: the paper's appendix
system (state p_hat, eta), used for the Floquet analysis and the fast path. The loop variant
(``esc.loop``) picks the filter and the integrator (``loops``), the robot variant the plant (``robots``).
With obstacles to discover (``scenario.has_online_map``) an ObstacleDetector reads q and f0 and feeds its
online map to the NavigationFunction's ``obstacle_map`` input.
"""

from __future__ import annotations

import dataclasses

from pydrake.common import RandomDistribution
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, Gain, RandomSource

from ..config.sensors import Quantized, sample_period
from ..model.sensor_models import quantize
from ..systems.sensing.navigation_function import NavigationFunction
from ..systems.sensing.obstacle_detector import ObstacleDetector
from ..systems.sensing.source_sensor import SourceSensor
from ..systems.sensing.source_trajectory import SourceTrajectory
from .loops import add_controller, add_filter_input, loop_builder
from .names import Port, System
from .robots import Plant, add_plant

__all__ = ["EscLoop", "add_esc_loop", "add_measurement", "add_noise_source", "anti_windup_limit", "sensor_chain_names"]


@dataclasses.dataclass
class EscLoop:
    """The systems of one ESC loop, added to a DiagramBuilder by ``add_esc_loop``, and its signals."""

    sensor: SourceSensor
    navigation: NavigationFunction
    filter: object  # HighPassFilter or DiscreteHighPassFilter
    esc: object  # one of the demodulator-integrators
    plant: Plant | None
    detector: ObstacleDetector | None = None
    barrier: object = None  # the LogBarrier of a normalized loop
    q: object = None  # OutputPort: the robot's (or the probe's) position

    def signals(self) -> dict:
        """The logged signals as {name: OutputPort}: the position q, the ESC centre p_hat, phi and e (and
        for a wheeled robot its pose and wheel speeds, for the quadrotor its attitude)."""
        out = {
            Port.Q: self.q,
            Port.P_HAT: self.esc.GetOutputPort(Port.P_HAT),
            Port.PHI: self.navigation.GetOutputPort(Port.PHI),
            Port.E: self.filter.GetOutputPort(Port.E),
        }
        if self.plant is not None and self.plant.pose is not None:
            out[Port.POSE] = self.plant.pose
            out[Port.WHEEL_SPEEDS] = self.plant.wheel_speeds
        if self.plant is not None and self.plant.attitude is not None:
            out[Port.ATTITUDE] = self.plant.attitude
        return out


def add_noise_source(builder: DiagramBuilder, scenario, prefix: str = ""):
    """The unit Gaussian samples of the measurement noise, held for ``source.noise_period`` (a
    RandomSource, seeded through the Context: ``Diagram.SetRandomContext``). Returns its output port."""
    noise = builder.AddNamedSystem(
        prefix + System.MEASUREMENT_NOISE, RandomSource(RandomDistribution.kGaussian, 1, scenario.source.noise_period)
    )
    return noise.get_output_port(0)


def sensor_chain_names(scenario, prefix: str = "") -> list[str]:
    """The names of the sensor models' systems, in the order of ``source.sensor``."""
    return [f"{prefix}{System.SENSOR_MODEL}{i}_{type(m).__name__}" for i, m in enumerate(scenario.source.sensor)]


def _add_sensor_chain(builder: DiagramBuilder, scenario, sensor, prefix: str) -> None:
    """sensor.y -> the models of ``source.sensor`` in order -> sensor.y_measured. Each model's state starts
    at what the chain makes of y(q(0), 0) (noise-free) before its first samples arrive."""
    field = scenario.make_source_field()
    period = sample_period(scenario.source.sensor)
    value = float(field.measure_from(*initial_position(scenario), source=field.source_position(0.0)))
    port = sensor.GetOutputPort(Port.Y)
    for name, model in zip(sensor_chain_names(scenario, prefix), scenario.source.sensor):
        stage = builder.AddNamedSystem(name, model.system(period, value))
        builder.Connect(port, stage.GetInputPort(Port.Y))
        port = stage.GetOutputPort(Port.Y_OUT)
        value = float(quantize(value, model.step)) if isinstance(model, Quantized) else value
    builder.Connect(port, sensor.GetInputPort(Port.Y_MEASURED))


def add_measurement(builder: DiagramBuilder, scenario, prefix: str = "", noise=None):
    """SourceSensor -> NavigationFunction (f0 and grad f0 connected; a moving source's p_s from a
    SourceTrajectory); their ``q`` inputs left open.

    With a ``source.sensor`` chain the sensor's y (plus the noise) runs through the chain's models, and its
    f0 is the transform of what comes out (``_add_sensor_chain``). With ``source.noise_std`` > 0 the measured y is the field's plus noise_std times unit Gaussian samples
    from ``noise``, an output port, or by default a new ``add_noise_source``: for the quadratic (y = f0) a
    Gain and an Adder after the sensor, for a field with a transform the Gain into the sensor's ``noise``
    input (f0 = g(y + noise_std w)), and with a sensor chain into it too (y + noise_std w into the chain).

    Returns:
        (sensor, navigation function, the measured f0 port).
    """
    field = scenario.make_source_field()
    src = scenario.source
    chain = bool(src.sensor)
    noisy_y = src.noise_std > 0 and (field.transforms or chain)
    sensor = builder.AddNamedSystem(prefix + System.SOURCE_SENSOR,
                                    SourceSensor(field, source_input=not field.is_static, noise_input=noisy_y,
                                                 measured_input=chain))
    if not field.is_static:  # p_s(t) once per evaluation, from a system of its own
        trajectory = builder.AddNamedSystem(prefix + System.SOURCE_TRAJECTORY, SourceTrajectory(field))
        builder.Connect(trajectory.GetOutputPort(Port.P_S), sensor.GetInputPort(Port.SOURCE_POSITION))
    nav = builder.AddNamedSystem(prefix + System.NAVIGATION_FUNCTION, NavigationFunction(scenario.make_obstacle_map()))
    f0 = sensor.GetOutputPort(Port.F0)
    if src.noise_std > 0:
        noise = add_noise_source(builder, scenario, prefix) if noise is None else noise
        gain = builder.AddNamedSystem(prefix + System.NOISE_GAIN, Gain(src.noise_std, 1))
        builder.Connect(noise, gain.get_input_port(0))
        if noisy_y:
            builder.Connect(gain.get_output_port(0), sensor.GetInputPort(Port.NOISE))
        else:
            adder = builder.AddNamedSystem(prefix + System.NOISY_F0, Adder(2, 1))
            builder.Connect(f0, adder.get_input_port(0))
            builder.Connect(gain.get_output_port(0), adder.get_input_port(1))
            f0 = adder.get_output_port(0)
    if chain:
        _add_sensor_chain(builder, scenario, sensor, prefix)
    builder.Connect(f0, nav.GetInputPort(Port.F0))
    builder.Connect(sensor.GetOutputPort(Port.GRAD_F0), nav.GetInputPort(Port.GRAD_F0))
    return sensor, nav, f0


def initial_position(scenario) -> tuple:
    """q(0) = p_hat(0) + alpha z(0), z(0) = (sin 0, -cos 0) = (0, -1) (and 0 on a third axis): the robot
    starts on the reference. A loop that commands the unicycle's twist has no reference: its axle starts
    at the start itself."""
    if loop_builder(scenario.esc.loop).commands_twist:
        return tuple(scenario.start)
    return (scenario.start[0], scenario.start[1] - scenario.esc.alpha) + tuple(scenario.start[2:])


def anti_windup_limit(scenario) -> float | None:
    """The cap on |p_hat'| for the ESC: the wheeled robot's linear limit when its spec asks for
    anti-windup, else None."""
    geometry = scenario.make_geometry()
    if not scenario.robot.anti_windup:
        return None
    return geometry.linear_limit if geometry is not None else getattr(scenario.robot, "max_speed", None)


def _add_detector(builder: DiagramBuilder, scenario, position, measured_f0, nav, prefix: str):
    nav_cfg = scenario.navigation
    detector = builder.AddNamedSystem(
        prefix + System.OBSTACLE_DETECTOR,
        ObstacleDetector(scenario.make_world(), scenario.make_obstacle_map(), scenario.make_source_field(),
                         scenario.detection, k_policy=nav_cfg.k_policy, inflation=nav_cfg.inflation,
                         bumpless=nav_cfg.bumpless, barrier=loop_builder(scenario.esc.loop).uses_barrier),
    )
    builder.Connect(position, detector.GetInputPort(Port.Q))
    builder.Connect(measured_f0, detector.GetInputPort(Port.F0))
    builder.Connect(detector.GetOutputPort(Port.OBSTACLE_MAP), nav.GetInputPort(Port.OBSTACLE_MAP))
    return detector


def add_esc_loop(builder: DiagramBuilder, scenario, prefix: str = "", with_plant: bool = True) -> EscLoop:
    """Add and connect the systems of the ESC + navigation-function loop of ``scenario``.

    Args:
        builder: the DiagramBuilder.
        scenario: a validated Scenario.
        prefix: prepended to every system name (two loops in one Diagram).
        with_plant: False places the probe at p_hat + alpha z (the appendix system, no plant).
    Returns:
        The EscLoop handles.
    """
    e = scenario.esc
    sensor, nav, measured_f0 = add_measurement(builder, scenario, prefix)
    hpf, esc = add_controller(builder, e, scenario.start, anti_windup_limit(scenario), prefix, scenario.robot)
    plant = None
    if with_plant:
        q0 = initial_position(scenario)
        plant = add_plant(builder, scenario.robot, esc, q0, prefix)
        position = plant.q
    else:
        position = esc.GetOutputPort(Port.REFERENCE)
    builder.Connect(position, sensor.GetInputPort(Port.Q))
    builder.Connect(position, nav.GetInputPort(Port.Q))
    y, barrier = add_filter_input(builder, e.loop, nav, prefix, measured_f0)
    builder.Connect(y, hpf.GetInputPort(Port.Y))
    if esc.HasInputPort(Port.POSE) and plant is not None:  # a seeker that logs its dither centre
        builder.Connect(plant.pose, esc.GetInputPort(Port.POSE))
    if esc.HasInputPort(Port.Y):  # an integrator that reads the measurement itself (the Newton loop's gate)
        builder.Connect(y, esc.GetInputPort(Port.Y))
    detector = None
    if scenario.has_online_map:
        detector = _add_detector(builder, scenario, position, measured_f0, nav, prefix)
    return EscLoop(sensor, nav, hpf, esc, plant, detector, barrier, position)
