"""The probe loop cut in two Diagrams, for the fast path: the memoryless measurement (input q, output y:
phi, or psi for a loop that uses the log barrier) and the controller (input y, output q = p_hat + alpha z,
and with ``logged`` also p_hat and eta). Compiled, each becomes one SymbolicVectorSystem with one vector
output; ``Layout`` says which slice of it is which signal, so no reader indexes by position.

With measurement noise the measurement's one vector input is the controller's output with the unit noise
sample appended: a compiled stage has one input port.
"""

from __future__ import annotations

import dataclasses

from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Demultiplexer

from .esc_loop import add_measurement, anti_windup_limit
from .loops import add_controller, add_filter_input
from .names import Port, System

__all__ = ["Layout", "Stages", "build_stages"]


@dataclasses.dataclass(frozen=True)
class Layout:
    """Names and sizes of the signals stacked in one vector output, in order."""

    signals: tuple[tuple[str, int], ...]

    @property
    def size(self) -> int:
        return sum(n for _, n in self.signals)

    def slice(self, name: str) -> slice:
        """The columns of signal ``name``."""
        i = 0
        for signal, n in self.signals:
            if signal == name:
                return slice(i, i + n)
            i += n
        raise KeyError(f"no signal {name!r} in {[s for s, _ in self.signals]}")

    def split(self, data):
        """{name: columns} of an (N, size) array."""
        return {name: data[:, self.slice(name)] for name, _ in self.signals}


@dataclasses.dataclass
class Stages:
    """The two stage Diagrams, what the controller stage outputs, and (system, port) pairs to compile."""

    measurement: Diagram
    controller: Diagram
    controller_layout: Layout
    controller_ports: list  # (system name, port name) per signal of controller_layout
    hpf: object
    integrator: object


def _measurement(scenario, layout: Layout) -> Diagram:
    """The measurement stage: input the position q (the first signal of ``layout``, with the unit noise
    sample appended when the source is noisy), output y (phi - offset, or psi - offset for a loop that uses the
    barrier)."""
    builder = DiagramBuilder()
    if scenario.source.noise_std > 0:
        sizes = [n for _, n in layout.signals] + [1]
        split = builder.AddNamedSystem(System.NOISE_SPLIT, Demultiplexer(sizes))
        builder.ExportInput(split.get_input_port(0), Port.Q_AND_NOISE)
        noise = split.get_output_port(split.num_output_ports() - 1)
        sensor, nav, _ = add_measurement(builder, scenario, noise=noise)
        builder.Connect(split.get_output_port(0), sensor.GetInputPort(Port.Q))
        builder.Connect(split.get_output_port(0), nav.GetInputPort(Port.Q))
    else:
        sensor, nav, _ = add_measurement(builder, scenario)
        q = builder.ExportInput(sensor.GetInputPort(Port.Q), Port.Q)
        builder.ConnectInput(q, nav.GetInputPort(Port.Q))
    y, _ = add_filter_input(builder, scenario.esc.loop, nav)
    builder.ExportOutput(y, Port.Y)
    measurement = builder.Build()
    measurement.set_name(System.MEASUREMENT_STAGE)
    return measurement


def build_stages(scenario, logged: bool = True) -> Stages:
    """The measurement and controller stages of ``scenario``'s probe loop.

    Args:
        scenario: a validated Scenario.
        logged: the controller also outputs p_hat and eta (for the loggers).
    Returns:
        The Stages.
    """
    signals = [(Port.Q, 2)] + ([(Port.P_HAT, 2), (Port.ETA, 1)] if logged else [])
    layout = Layout(tuple(signals))
    builder = DiagramBuilder()
    hpf, esc = add_controller(builder, scenario.esc, scenario.start, anti_windup_limit(scenario))
    builder.ExportInput(hpf.GetInputPort(Port.Y), Port.Y)
    source = {Port.Q: (esc, Port.REFERENCE), Port.P_HAT: (esc, Port.P_HAT), Port.ETA: (hpf, Port.ETA)}
    for name, _ in signals:
        system, port = source[name]
        builder.ExportOutput(system.GetOutputPort(port), name)
    controller = builder.Build()
    controller.set_name(System.CONTROLLER_STAGE)
    ports = [(source[name][0].get_name(), source[name][1]) for name, _ in signals]
    return Stages(_measurement(scenario, layout), controller, layout, ports, hpf, esc)
