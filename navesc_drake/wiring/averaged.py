"""The averaged model as its own little loop: the same SourceSensor and NavigationFunction classes as the
ESC loop feed grad phi (grad psi for a loop that uses the log barrier) to an AveragedModel."""

from __future__ import annotations

import dataclasses

from pydrake.systems.framework import DiagramBuilder

from ..errors import ScenarioError
from ..systems.esc.averaged_model import AveragedModel
from ..systems.sensing.navigation_function import NavigationFunction
from ..systems.sensing.source_sensor import SourceSensor
from .esc_loop import anti_windup_limit
from .loops import add_filter_input, loop_builder
from .names import Port, System

__all__ = ["AveragedLoop", "add_averaged_model"]


@dataclasses.dataclass
class AveragedLoop:
    """The averaged model and the sensor and navigation function that feed it grad phi."""

    sensor: SourceSensor
    navigation: NavigationFunction
    model: AveragedModel
    barrier: object = None

    def signals(self) -> dict:
        return {Port.P_AV: self.model.GetOutputPort(Port.P_AV)}


def add_averaged_model(builder: DiagramBuilder, scenario, prefix: str = System.AVERAGED_PREFIX) -> AveragedLoop:
    """Add the averaged model p_av' = K [I + (h/omega) J] grad phi(p_av), from p_av(0) = the start.

    For the normalized loop the model integrates grad psi from a LogBarrier, with the speed
    normalisation (``AveragedModel(speed=V)``).

    Returns:
        The AveragedLoop handles; its systems are named with ``prefix``.
    """
    e = scenario.esc
    if not loop_builder(e.loop).averaged:
        raise ScenarioError(f"!{type(e.loop).__name__} has no averaged model to run beside it "
                            f"({loop_builder(e.loop).why_not_averaged})", "esc.loop", scenario.name)
    sensor = builder.AddNamedSystem(prefix + System.SOURCE_SENSOR, SourceSensor(scenario.make_source_field()))
    nav = builder.AddNamedSystem(prefix + System.NAVIGATION_FUNCTION, NavigationFunction(scenario.make_obstacle_map()))
    cap = anti_windup_limit(scenario)  # as the loop's own integrator: the speed no faster than the robot
    speed = dict(speed=e.loop.speed if cap is None else min(e.loop.speed, cap), speed_filter=e.loop.speed_filter) \
        if e.is_normalized else {}
    model = builder.AddNamedSystem(
        prefix + System.AVERAGED_MODEL, AveragedModel(e.omega, e.alpha, e.C, e.h, p_av0=tuple(scenario.start), phase=e.demodulation_phase,
                                                       phase3=e.demodulation_phases(scenario.dimension)[-1], **speed)
    )
    p_av = model.GetOutputPort(Port.P_AV)
    builder.Connect(p_av, sensor.GetInputPort(Port.Q))
    builder.Connect(p_av, nav.GetInputPort(Port.Q))
    builder.Connect(sensor.GetOutputPort(Port.F0), nav.GetInputPort(Port.F0))
    builder.Connect(sensor.GetOutputPort(Port.GRAD_F0), nav.GetInputPort(Port.GRAD_F0))
    _, barrier = add_filter_input(builder, e.loop, nav, prefix)
    gradient = nav.GetOutputPort(Port.GRAD_PHI) if barrier is None else barrier.GetOutputPort(Port.GRAD_PSI)
    builder.Connect(gradient, model.GetInputPort(Port.GRAD_PHI))
    return AveragedLoop(sensor, nav, model, barrier)
