"""The Diagrams the project simulates, each built from ``add_esc_loop`` (and ``add_averaged_model``):
the modular loop with its loggers and collision monitor, the probe loop of the paper's appendix, the loop
beside its averaged model, and the continuous and sampled loops side by side.

Each ``build_*`` returns a ``Built``: the Diagram and the handles of what was added to it, so no caller
looks a system or a port up by name or reads a signal by position.
"""

from __future__ import annotations

import dataclasses

from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from ..config.esc import Paper, Sampled
from ..model.footprint import Point
from ..systems.sensing.collision_monitor import CollisionMonitor
from .averaged import AveragedLoop, add_averaged_model
from .esc_loop import EscLoop, add_esc_loop
from .names import Port, System, logger_name

__all__ = ["Built", "build_continuous_and_discrete", "build_diagram", "build_probe_loop", "build_side_by_side"]


@dataclasses.dataclass
class Built:
    """A built Diagram, its loop(s) and its loggers ({signal: VectorLogSink}; per prefix for two loops)."""

    diagram: Diagram
    loop: EscLoop
    loggers: dict = dataclasses.field(default_factory=dict)
    averaged: AveragedLoop | None = None
    monitor: CollisionMonitor | None = None
    loops: dict = dataclasses.field(default_factory=dict)  # prefix -> EscLoop, for several loops

    def signals(self) -> dict:
        """{signal: OutputPort} of every logged signal (the loop's, and p_av beside an averaged model)."""
        out = self.loop.signals()
        if self.averaged is not None:
            out.update(self.averaged.signals())
        return out


def add_loggers(builder: DiagramBuilder, signals: dict, period: float, prefix: str = "") -> dict:
    """A VectorLogSink per signal, named ``<prefix><signal>_logger``, publishing every ``period``."""
    out = {}
    for name, port in signals.items():
        out[name] = LogVectorOutput(port, builder, period)
        out[name].set_name(logger_name(name, prefix))
    return out


def add_monitor(builder: DiagramBuilder, scenario, loop: EscLoop) -> CollisionMonitor:
    """A CollisionMonitor on the loop's robot: its pose for a footprint with extent, else its position."""
    footprint = scenario.make_footprint()
    monitor = builder.AddNamedSystem(System.COLLISION_MONITOR, CollisionMonitor(scenario.make_world(), footprint))
    if loop.plant is not None and loop.plant.pose is not None and type(footprint) is not Point and scenario.dimension == 2:
        builder.Connect(loop.plant.pose, monitor.GetInputPort(Port.POSE))
    else:
        builder.Connect(loop.q, monitor.GetInputPort(Port.Q))
    return monitor


def _build(scenario, suffix, with_loggers, with_monitor, with_plant=True, with_averaged=False) -> Built:
    """The loop of ``scenario`` (and the averaged model beside it), its loggers and monitor, in a Diagram
    named ``navesc_<scenario><suffix>``."""
    builder = DiagramBuilder()
    loop = add_esc_loop(builder, scenario, with_plant=with_plant)
    averaged = add_averaged_model(builder, scenario) if with_averaged else None
    signals = loop.signals() | (averaged.signals() if averaged is not None else {})
    logs = add_loggers(builder, signals, scenario.log_period) if with_loggers else {}
    monitor = add_monitor(builder, scenario, loop) if with_monitor else None
    diagram = builder.Build()
    diagram.set_name(f"navesc_{scenario.name}{suffix}")
    return Built(diagram, loop, logs, averaged, monitor)


def build_diagram(scenario, with_loggers: bool = True, with_monitor: bool = False) -> Built:
    """The ESC loop of ``scenario``, with loggers ``<signal>_logger`` for q, p_hat, phi and e (and pose and
    wheel speeds for a wheeled robot, the attitude for the quadrotor), optionally a CollisionMonitor that
    ends the run when the robot touches a real obstacle or the wall.

    Args:
        scenario: a validated Scenario.
        with_loggers: log the signals every ``scenario.log_period``.
        with_monitor: add the CollisionMonitor.
    Returns:
        A Built: ``.diagram`` and the handles.
    """
    return _build(scenario, "", with_loggers, with_monitor)


def build_probe_loop(scenario, with_loggers: bool = False) -> Built:
    """The paper's appendix system: the ESC loop with the probe at p_hat + alpha z (no plant). For the
    velocity-actuated particle it is the same loop, since the particle sits at q = p_hat + alpha z.

    Args:
        scenario: a validated Scenario.
        with_loggers: log q (the probe), p_hat, phi and e.
    Returns:
        A Built (state p_hat, eta: what the Floquet analysis and the fast path use).
    """
    return _build(scenario, "_probe_loop", with_loggers, False, with_plant=False)


def build_side_by_side(scenario, with_loggers: bool = True, with_monitor: bool = False,
                       with_plant: bool = True) -> Built:
    """One Diagram holding the ESC loop and the averaged model from the same start, logged together
    (loggers q, p_hat, phi, e and p_av).

    Args:
        scenario: a validated Scenario.
        with_loggers, with_monitor: as ``build_diagram``.
        with_plant: False for the probe loop beside the averaged model (as ``build_probe_loop``).
    Returns:
        A Built with ``averaged`` set.
    """
    return _build(scenario, "_side_by_side", with_loggers, with_monitor, with_plant, with_averaged=True)


def build_continuous_and_discrete(scenario, sample_ratio: float = 10.0) -> Built:
    """The continuous ESC loop and its sampled twin (omega_s = sample_ratio * omega) in one Diagram, from
    the same start, with loggers ``continuous_<signal>_logger`` and ``discrete_<signal>_logger``
    (``Built.loggers`` keyed by prefix, then signal).

    Args:
        scenario: a validated Scenario.
        sample_ratio: omega_s / omega of the sampled twin.
    Returns:
        A Built with ``loops`` ``{"continuous_": EscLoop, "discrete_": EscLoop}``.
    """
    builder = DiagramBuilder()
    loops, logs = {}, {}
    for prefix, sc in variants_continuous_and_discrete(scenario, sample_ratio).items():
        loops[prefix] = add_esc_loop(builder, sc, prefix=prefix)
        logs[prefix] = add_loggers(builder, loops[prefix].signals(), scenario.log_period, prefix)
    diagram = builder.Build()
    diagram.set_name(f"navesc_{scenario.name}_continuous_and_discrete")
    return Built(diagram, loops["continuous_"], logs, loops=loops)


def variants_continuous_and_discrete(scenario, sample_ratio: float) -> dict:
    """{prefix: scenario} for the continuous loop (the paper's) and the sampled one."""
    def with_loop(loop):
        return dataclasses.replace(scenario, esc=dataclasses.replace(scenario.esc, loop=loop))

    return {"continuous_": with_loop(Paper()), "discrete_": with_loop(Sampled(float(sample_ratio)))}
