"""The fast path: the probe loop (for the velocity-actuated particle, q = p_hat + alpha z exactly)
compiled in two C++ SymbolicVectorSystems, the measurement (phi, evaluated once per step) and the
controller (filter and integrator); the sampled ESC compiles to discrete SymbolicVectorSystems;
measurement noise stays Drake's RandomSource beside them, its samples appended to the measurement's input.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, Multiplexer, VectorLogSink

from ..model.log_barrier import phi_from_psi
from ..wiring.compiled import symbolic_system
from ..wiring.diagrams import build_probe_loop
from ..wiring.esc_loop import add_noise_source
from ..wiring.loops import loop_builder
from ..wiring.names import Port, System
from ..wiring.stages import Layout, build_stages

__all__ = ["FastLoop", "fast_diagram", "fast_signals"]


@dataclasses.dataclass
class FastLoop:
    """The fast path's Diagram, a Context with its initial state, and its loggers (None when built
    without; the controller then outputs q alone): the controller's output (``layout``: q, p_hat, eta) and
    the measurement's output y (phi, or psi for the normalized loop; e = y - eta)."""

    diagram: Diagram
    context: Context
    controller_log: VectorLogSink | None
    measurement_log: VectorLogSink | None
    controller: Diagram  # the controller stage's LeafSystems, which define the compiled equations
    integrator: object  # the controller stage's demodulator-integrator
    layout: Layout

    def p_hat(self, context: Context) -> np.ndarray:
        """p_hat read from a Context of ``diagram``: the compiled state put back into the controller
        stage's own Diagram, whose demodulator-integrator reads it out."""
        compiled = self.diagram.GetSubsystemByName(System.COMPILED_CONTROLLER).GetMyContextFromRoot(context)
        stage = self.controller.CreateDefaultContext()
        if compiled.num_discrete_state_groups():  # one group compiled, one group per LeafSystem here
            x, i = compiled.get_discrete_state_vector().CopyToVector(), 0
            for g in range(stage.num_discrete_state_groups()):
                n = stage.get_discrete_state(g).size()
                stage.SetDiscreteState(g, x[i : i + n])
                i += n
        else:
            stage.SetContinuousState(compiled.get_continuous_state_vector().CopyToVector())
        stage.SetTime(context.get_time())
        return self.integrator.GetOutputPort(Port.P_HAT).Eval(self.integrator.GetMyContextFromRoot(stage)).copy()


def _initial_controller_context(scenario, stages):
    """The controller stage's Context with the probe loop's state after its initialization events
    (eta(0) = y(0), with the same seeded noise as the modular path)."""
    probe = build_probe_loop(scenario)
    probe_context = probe.diagram.CreateDefaultContext()
    if scenario.source.noise_std > 0:
        probe.diagram.SetRandomContext(probe_context, RandomGenerator(scenario.source.noise_seed))
    Simulator(probe.diagram, probe_context).Initialize()
    context = stages.controller.CreateDefaultContext()
    for source, target in ((probe.loop.filter, stages.hpf), (probe.loop.esc, stages.integrator)):
        src = source.GetMyContextFromRoot(probe_context)
        dst = target.GetMyContextFromRoot(context)
        if scenario.esc.is_discrete:
            dst.SetDiscreteState(src.get_discrete_state_vector().CopyToVector())
        else:
            dst.SetContinuousState(src.get_continuous_state_vector().CopyToVector())
    return context


def fast_diagram(scenario, logged: bool = True) -> FastLoop:
    """The measurement and controller stages (``build_stages``), each compiled into a SymbolicVectorSystem,
    in a loop.

    Args:
        scenario: a validated Scenario (known map, particle).
        logged: the controller also outputs p_hat and eta and both stages' outputs are logged every
            ``scenario.log_period``; without, the Diagram holds only the two compiled stages (and the noise
            source), for runs that need only the final state (the benchmark).
    Returns:
        The FastLoop.
    """
    e = scenario.esc
    noisy = scenario.source.noise_std > 0
    stages = build_stages(scenario, logged=logged)
    ctrl, x0 = symbolic_system(stages.controller, stages.controller_ports, _initial_controller_context(scenario, stages),
                               name=System.COMPILED_CONTROLLER)
    width = ctrl.get_output_port().size()
    meas, _ = symbolic_system(stages.measurement, name=System.COMPILED_MEASUREMENT, input_size=width,
                              stateless_period=e.sample_period)
    builder = DiagramBuilder()
    ctrl, meas = builder.AddSystem(ctrl), builder.AddSystem(meas)
    if noisy:  # the noise stays Drake's RandomSource; its samples join the controller's output
        mux = builder.AddNamedSystem(System.NOISE_MUX, Multiplexer([width, 1]))
        builder.Connect(ctrl.get_output_port(), mux.get_input_port(0))
        builder.Connect(add_noise_source(builder, scenario), mux.get_input_port(1))
        builder.Connect(mux.get_output_port(0), meas.get_input_port())
    else:
        builder.Connect(ctrl.get_output_port(), meas.get_input_port())
    builder.Connect(meas.get_output_port(), ctrl.get_input_port())
    controller_log = measurement_log = None
    if logged:
        controller_log = LogVectorOutput(ctrl.get_output_port(), builder, scenario.log_period)
        measurement_log = LogVectorOutput(meas.get_output_port(), builder, scenario.log_period)
    diagram = builder.Build()
    diagram.set_name(f"navesc_{scenario.name}_fast")
    context = diagram.CreateDefaultContext()
    if noisy:
        diagram.SetRandomContext(context, RandomGenerator(scenario.source.noise_seed))
    compiled = ctrl.GetMyContextFromRoot(context)
    compiled.SetDiscreteState(x0) if e.is_discrete else compiled.SetContinuousState(x0)
    return FastLoop(diagram, context, controller_log, measurement_log, stages.controller, stages.integrator,
                    stages.controller_layout)


def fast_signals(loop: FastLoop, scenario, context) -> tuple[np.ndarray, dict]:
    """(t, {q, p_hat, phi, e}) from the fast loop's logs after a run."""
    log = loop.controller_log.FindLog(context)
    out = loop.layout.split(log.data().T)
    y = loop.measurement_log.FindLog(context).data().T
    # phi from the filter's input: y itself, or its inverse barrier transform for a loop that uses one
    phi = phi_from_psi(y) if loop_builder(scenario.esc.loop).uses_barrier else y
    return log.sample_times(), {Port.Q: out[Port.Q], Port.P_HAT: out[Port.P_HAT], Port.PHI: phi,
                                Port.E: y - out[Port.ETA]}
