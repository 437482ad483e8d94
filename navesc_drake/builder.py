"""Wiring: the paper's Fig. ES_NV as a Drake Diagram. The systems know nothing of each other; this is
where they meet.

    ParticlePlant --q--> SourceSensor --f0--> NavigationFunction --phi--> HighPassFilter --e-->
    DemodulatorIntegrator --reference_velocity--> ParticlePlant

The sensor reads at the plant's actual position q; NavigationFunction also reads q (for beta(q)). With
``with_plant=False`` the probe is placed at the reference p_hat + alpha z directly: the paper's appendix
system (Eq. es_ode2), state (p_hat, eta), used for the Floquet analysis and the fast path. With
``esc.sample_ratio > 0`` the filter and the integrator are their discretised versions (periodic updates at
T_s = 2 pi / omega_s, zero-order hold on the command), as in the paper's robot runs.

With obstacles to discover (``scenario.has_online_map``) an ObstacleDetector reads q and f0 and feeds its
online map to the NavigationFunction's ``obstacle_map`` input.

The averaged model (``add_averaged_model``) is its own little loop of the same SourceSensor and
NavigationFunction classes feeding ``grad_phi`` to an AveragedModel.
"""

from __future__ import annotations

import dataclasses
import math

from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.common import RandomDistribution
from pydrake.systems.primitives import Adder, Demultiplexer, Gain, LogVectorOutput, RandomSource, VectorLogSink

from .averaged_model import AveragedModel
from .collision_monitor import CollisionMonitor
from .demodulator_integrator import DemodulatorIntegrator
from .discrete_demodulator_integrator import DiscreteDemodulatorIntegrator
from .discrete_high_pass_filter import DiscreteHighPassFilter
from .high_pass_filter import HighPassFilter
from .log_barrier import LogBarrier
from .navigation_function import NavigationFunction
from .normalized_demodulator_integrator import NormalizedDemodulatorIntegrator
from .obstacle_detector import ObstacleDetector
from .particle_plant import ParticlePlant
from .tracking_controller import TrackingController
from .wheeled_plant import WheeledPlant
from .scenario import Scenario
from .source_sensor import SourceSensor


@dataclasses.dataclass
class EscLoop:
    """The systems of one ESC loop, added to a DiagramBuilder by ``add_esc_loop``."""

    sensor: SourceSensor
    navigation: NavigationFunction
    filter: HighPassFilter
    esc: DemodulatorIntegrator | NormalizedDemodulatorIntegrator
    plant: ParticlePlant | WheeledPlant | None
    detector: ObstacleDetector | None = None
    tracker: TrackingController | None = None
    barrier: LogBarrier | None = None

    def signals(self) -> dict:
        """The logged signals: robot position q, ESC centre p_hat, phi and e (and for a wheeled robot its
        pose and wheel speeds)."""
        q = self.plant.GetOutputPort("q") if self.plant is not None else self.esc.GetOutputPort("reference")
        out = {
            "q": q,
            "p_hat": self.esc.GetOutputPort("p_hat"),
            "phi": self.navigation.GetOutputPort("phi"),
            "e": self.filter.GetOutputPort("e"),
        }
        if self.tracker is not None:
            out["pose"] = self.plant.GetOutputPort("pose")
            out["wheel_speeds"] = self.plant.GetOutputPort("wheel_speeds")
        return out


@dataclasses.dataclass
class AveragedLoop:
    """The averaged model and the sensor and navigation function that feed it grad phi."""

    sensor: SourceSensor
    navigation: NavigationFunction
    model: AveragedModel
    barrier: LogBarrier | None = None

    def signals(self) -> dict:
        return {"p_av": self.model.GetOutputPort("p_av")}


def add_noise_source(builder: DiagramBuilder, scenario: Scenario, prefix: str = ""):
    """The unit Gaussian samples of the measurement noise, held for ``source.noise_period`` (a
    RandomSource, seeded through the Context: ``Diagram.SetRandomContext``)."""
    src = scenario.source
    noise = builder.AddNamedSystem(
        prefix + "measurement_noise", RandomSource(RandomDistribution.kGaussian, 1, src.noise_period)
    )
    return noise.get_output_port(0)


def add_measurement(builder: DiagramBuilder, scenario: Scenario, prefix: str = "", noise=None):
    """SourceSensor -> NavigationFunction (f0 and grad f0 connected); their ``q`` inputs left open. With
    ``source.noise_std`` > 0 the measured f0 is the sensor's plus noise_std times unit Gaussian samples
    (a Gain and an Adder) from ``noise``, an output port, or by default a new ``add_noise_source``."""
    sensor = builder.AddNamedSystem(prefix + "source_sensor", SourceSensor(scenario.make_source_field()))
    nav = builder.AddNamedSystem(
        prefix + "navigation_function", NavigationFunction(scenario.make_obstacle_map())
    )
    f0 = sensor.GetOutputPort("f0")
    src = scenario.source
    if src.noise_std > 0:
        noise = add_noise_source(builder, scenario, prefix) if noise is None else noise
        gain = builder.AddNamedSystem(prefix + "noise_std", Gain(src.noise_std, 1))
        adder = builder.AddNamedSystem(prefix + "noisy_f0", Adder(2, 1))
        builder.Connect(noise, gain.get_input_port(0))
        builder.Connect(f0, adder.get_input_port(0))
        builder.Connect(gain.get_output_port(0), adder.get_input_port(1))
        f0 = adder.get_output_port(0)
    builder.Connect(f0, nav.GetInputPort("f0"))
    builder.Connect(sensor.GetOutputPort("grad_f0"), nav.GetInputPort("grad_f0"))
    return sensor, nav, f0


def add_filter_input(builder: DiagramBuilder, scenario: Scenario, nav: NavigationFunction, prefix: str = ""):
    """The measurement the high-pass filter reads: the NavigationFunction's ``y`` for the paper's loop,
    and for the normalized loop a LogBarrier's psi of it (returns (port, LogBarrier or None))."""
    if not scenario.esc.is_normalized:
        return nav.GetOutputPort("y"), None
    barrier = builder.AddNamedSystem(prefix + "log_barrier", LogBarrier())
    builder.Connect(nav.GetOutputPort("y"), barrier.GetInputPort("y"))
    builder.Connect(nav.GetOutputPort("grad_phi"), barrier.GetInputPort("grad_phi"))
    return barrier.GetOutputPort("psi"), barrier


def add_controller(builder: DiagramBuilder, scenario: Scenario, prefix: str = ""):
    """HighPassFilter -> DemodulatorIntegrator (continuous or discretised; normalized for
    ``esc.loop: normalized``); the filter's ``y`` left open."""
    e = scenario.esc
    start = scenario.start
    geometry = scenario.make_geometry()
    # anti-windup: the centre no faster than the robot's linear limit
    vmax = geometry.linear_limit if geometry is not None and scenario.robot.anti_windup else None
    if e.is_discrete:
        hpf = DiscreteHighPassFilter(e.h, e.sample_period)
        esc = DiscreteDemodulatorIntegrator(e.omega, e.alpha, e.C, e.sample_period, tuple(start), vmax)
    elif e.is_normalized:
        hpf = HighPassFilter(e.h)
        speed = e.speed if vmax is None else min(e.speed, vmax)
        esc = NormalizedDemodulatorIntegrator(e.omega, e.alpha, e.C, speed, e.speed_filter, tuple(start))
    else:
        hpf = HighPassFilter(e.h)
        esc = DemodulatorIntegrator(e.omega, e.alpha, e.C, tuple(start), vmax)
    hpf = builder.AddNamedSystem(prefix + "high_pass_filter", hpf)
    esc = builder.AddNamedSystem(prefix + "demodulator_integrator", esc)
    builder.Connect(hpf.GetOutputPort("e"), esc.GetInputPort("e"))
    return hpf, esc


def add_esc_loop(
    builder: DiagramBuilder, scenario: Scenario, prefix: str = "", with_plant: bool = True
) -> EscLoop:
    """Add and connect the systems of the ESC + navigation-function loop."""
    e = scenario.esc
    start = scenario.start
    sensor, nav, measured_f0 = add_measurement(builder, scenario, prefix)
    hpf, esc = add_controller(builder, scenario, prefix)
    plant = tracker = None
    # q(0) = p_hat(0) + alpha z(0), z(0) = (sin 0, -cos 0) = (0, -1): the robot starts on the reference.
    q0 = (start[0], start[1] - e.alpha)
    if with_plant and scenario.is_wheeled:
        heading = math.radians(scenario.robot.heading_deg)
        plant = builder.AddNamedSystem(
            prefix + scenario.robot.model, WheeledPlant(scenario.make_geometry(), q0 + (heading,))
        )
        tracker = builder.AddNamedSystem(prefix + "tracking_controller", TrackingController(scenario.robot.tracking_gain))
        builder.Connect(esc.GetOutputPort("reference"), tracker.GetInputPort("reference"))
        builder.Connect(esc.GetOutputPort("reference_velocity"), tracker.GetInputPort("reference_velocity"))
        builder.Connect(plant.GetOutputPort("q"), tracker.GetInputPort("q"))
        builder.Connect(tracker.GetOutputPort("velocity"), plant.GetInputPort("velocity"))
        position = plant.GetOutputPort("q")
    elif with_plant:
        plant = builder.AddNamedSystem(prefix + "particle", ParticlePlant(q0))
        builder.Connect(esc.GetOutputPort("reference_velocity"), plant.GetInputPort("velocity"))
        position = plant.GetOutputPort("q")
    else:
        position = esc.GetOutputPort("reference")
    builder.Connect(position, sensor.GetInputPort("q"))
    builder.Connect(position, nav.GetInputPort("q"))
    y, barrier = add_filter_input(builder, scenario, nav, prefix)
    builder.Connect(y, hpf.GetInputPort("y"))
    detector = None
    if scenario.has_online_map:
        nav_cfg = scenario.navigation
        detector = builder.AddNamedSystem(
            prefix + "obstacle_detector",
            ObstacleDetector(
                scenario.make_world(),
                scenario.make_obstacle_map(),
                scenario.make_source_field(),
                scenario.detection,
                k_policy=nav_cfg.k_policy,
                inflation=nav_cfg.inflation,
                bumpless=nav_cfg.bumpless,
                k_max=nav_cfg.adaptive_k_max,
            ),
        )
        builder.Connect(position, detector.GetInputPort("q"))
        builder.Connect(measured_f0, detector.GetInputPort("f0"))
        builder.Connect(detector.GetOutputPort("obstacle_map"), nav.GetInputPort("obstacle_map"))
    return EscLoop(sensor, nav, hpf, esc, plant, detector, tracker, barrier)


def build_probe_loop(scenario: Scenario, with_loggers: bool = False) -> Diagram:
    """The paper's appendix system as a Diagram: the ESC loop with the probe at p_hat + alpha z (no plant).
    For the velocity-actuated particle it is the same loop, since the particle sits at q = p_hat + alpha z."""
    scenario.validate()
    builder = DiagramBuilder()
    loop = add_esc_loop(builder, scenario, with_plant=False)
    if with_loggers:
        _add_loggers(builder, loop.signals(), scenario.log_period)
    diagram = builder.Build()
    diagram.set_name(f"navesc_{scenario.name}_probe_loop")
    return diagram


def build_stages(scenario: Scenario, logged: bool = True):
    """The probe loop cut in two Diagrams, for the fast path: the memoryless measurement (input q,
    output y: phi, or psi for the normalized loop) and the controller (input y, outputs
    q = p_hat + alpha z, and with ``logged`` also p_hat and eta, for the loggers).

    With measurement noise the measurement's one vector input is the controller's output with the unit
    noise sample appended, [q (2), (p_hat (2), eta (1),) noise (1)]: a compiled stage has one input port.
    """
    builder = DiagramBuilder()
    if scenario.source.noise_std > 0:
        split = builder.AddNamedSystem("split", Demultiplexer([2, 3, 1] if logged else [2, 1]))
        builder.ExportInput(split.get_input_port(0), "q_and_noise")
        noise = split.get_output_port(split.num_output_ports() - 1)
        sensor, nav, _ = add_measurement(builder, scenario, noise=noise)
        builder.Connect(split.get_output_port(0), sensor.GetInputPort("q"))
        builder.Connect(split.get_output_port(0), nav.GetInputPort("q"))
    else:
        sensor, nav, _ = add_measurement(builder, scenario)
        q = builder.ExportInput(sensor.GetInputPort("q"), "q")
        builder.ConnectInput(q, nav.GetInputPort("q"))
    y, _ = add_filter_input(builder, scenario, nav)
    builder.ExportOutput(y, "y")
    measurement = builder.Build()
    measurement.set_name("measurement")
    builder = DiagramBuilder()
    hpf, esc = add_controller(builder, scenario)
    builder.ExportInput(hpf.GetInputPort("y"), "y")
    builder.ExportOutput(esc.GetOutputPort("reference"), "q")
    if logged:
        builder.ExportOutput(esc.GetOutputPort("p_hat"), "p_hat")
        builder.ExportOutput(hpf.GetOutputPort("eta"), "eta")
    controller = builder.Build()
    controller.set_name("controller")
    return measurement, controller


def add_averaged_model(builder: DiagramBuilder, scenario: Scenario, prefix: str = "averaged_") -> AveragedLoop:
    """Add the averaged model p_av' = K [I + (h/omega) J] grad phi(p_av), from p_av(0) = the start (for the
    normalized loop: of grad psi from a LogBarrier, with the speed normalisation)."""
    e = scenario.esc
    sensor = builder.AddNamedSystem(prefix + "source_sensor", SourceSensor(scenario.make_source_field()))
    nav = builder.AddNamedSystem(
        prefix + "navigation_function", NavigationFunction(scenario.make_obstacle_map())
    )
    speed = dict(speed=e.speed, speed_filter=e.speed_filter) if e.is_normalized else {}
    model = builder.AddNamedSystem(
        prefix + "model", AveragedModel(e.omega, e.alpha, e.C, e.h, p_av0=tuple(scenario.start), **speed)
    )
    p_av = model.GetOutputPort("p_av")
    builder.Connect(p_av, sensor.GetInputPort("q"))
    builder.Connect(p_av, nav.GetInputPort("q"))
    builder.Connect(sensor.GetOutputPort("f0"), nav.GetInputPort("f0"))
    builder.Connect(sensor.GetOutputPort("grad_f0"), nav.GetInputPort("grad_f0"))
    _, barrier = add_filter_input(builder, scenario, nav, prefix)
    gradient = nav.GetOutputPort("grad_phi") if barrier is None else barrier.GetOutputPort("grad_psi")
    builder.Connect(gradient, model.GetInputPort("grad_phi"))
    return AveragedLoop(sensor, nav, model, barrier)


def _add_monitor(builder, scenario: Scenario, loop: EscLoop) -> None:
    footprint = scenario.make_footprint() if scenario.is_wheeled else None
    monitor = builder.AddNamedSystem("collision_monitor", CollisionMonitor(scenario.make_world(), footprint))
    if loop.tracker is not None and footprint is not None and footprint.shape != "point":
        builder.Connect(loop.plant.GetOutputPort("pose"), monitor.GetInputPort("pose"))
    else:
        builder.Connect(loop.signals()["q"], monitor.GetInputPort("q"))


def _add_loggers(builder, signals: dict, period: float) -> None:
    for name, port in signals.items():
        LogVectorOutput(port, builder, period).set_name(f"{name}_logger")


def build_diagram(scenario: Scenario, with_loggers: bool = True, with_monitor: bool = False) -> Diagram:
    """The ESC loop of ``scenario``, with loggers named ``<signal>_logger`` for q, p_hat, phi and e, and
    optionally a CollisionMonitor that ends the run when the robot touches a real obstacle or the wall."""
    scenario.validate()
    builder = DiagramBuilder()
    loop = add_esc_loop(builder, scenario)
    if with_loggers:
        _add_loggers(builder, loop.signals(), scenario.log_period)
    if with_monitor:
        _add_monitor(builder, scenario, loop)
    diagram = builder.Build()
    diagram.set_name(f"navesc_{scenario.name}")
    return diagram


def build_side_by_side(scenario: Scenario, with_loggers: bool = True, with_monitor: bool = False) -> Diagram:
    """One Diagram holding the ESC loop and the averaged model from the same start, logged together
    (loggers q, p_hat, phi, e and p_av)."""
    scenario.validate()
    builder = DiagramBuilder()
    loop = add_esc_loop(builder, scenario)
    averaged = add_averaged_model(builder, scenario)
    if with_loggers:
        _add_loggers(builder, {**loop.signals(), **averaged.signals()}, scenario.log_period)
    if with_monitor:
        _add_monitor(builder, scenario, loop)
    diagram = builder.Build()
    diagram.set_name(f"navesc_{scenario.name}_side_by_side")
    return diagram


def build_continuous_and_discrete(scenario: Scenario, sample_ratio: float = 10.0) -> Diagram:
    """The continuous ESC loop and its discretised twin (omega_s = sample_ratio * omega) in one Diagram,
    from the same start, with loggers ``continuous_<signal>_logger`` and ``discrete_<signal>_logger``."""
    scenario.validate()
    continuous = dataclasses.replace(scenario, esc=dataclasses.replace(scenario.esc, sample_ratio=0.0))
    discrete = dataclasses.replace(scenario, esc=dataclasses.replace(scenario.esc, sample_ratio=float(sample_ratio)))
    builder = DiagramBuilder()
    for prefix, sc in (("continuous_", continuous), ("discrete_", discrete)):
        loop = add_esc_loop(builder, sc, prefix=prefix)
        for name, port in loop.signals().items():
            LogVectorOutput(port, builder, scenario.log_period).set_name(f"{prefix}{name}_logger")
    diagram = builder.Build()
    diagram.set_name(f"navesc_{scenario.name}_continuous_and_discrete")
    return diagram


def signal_ports(diagram: Diagram) -> dict:
    """{signal: (system name, port name)} for the signals a built diagram carries."""
    names = {s.get_name() for s in diagram.GetSystems()}
    table = {
        "q": ("particle", "q"),
        "p_hat": ("demodulator_integrator", "p_hat"),
        "phi": ("navigation_function", "phi"),
        "e": ("high_pass_filter", "e"),
        "p_av": ("averaged_model", "p_av"),
    }
    if "particle" not in names:
        table["q"] = ("demodulator_integrator", "reference")
    return {k: v for k, v in table.items() if v[0] in names}


def loggers(diagram: Diagram) -> dict[str, VectorLogSink]:
    names = {s.get_name() for s in diagram.GetSystems()}
    return {
        name[: -len("_logger")]: diagram.GetSubsystemByName(name)
        for name in sorted(names)
        if name.endswith("_logger")
    }
