"""Compiling Diagrams of the project's LeafSystems into C++ SymbolicVectorSystems.

The LeafSystems stay the definition of the model. ``symbolic_system`` converts a Diagram with
``ToSymbolic()``, evaluates its time derivatives (or its periodic discrete update) and the requested output
ports on symbolic time, state and input, and hands the expressions to a SymbolicVectorSystem: evaluated
in C++, no Python call per step. The parameters (the obstacle map) and the initial state (after the
initialization events, e.g. the HighPassFilter's eta(0) = y(0)) are taken from a Context of the original
Diagram, so a map changed there is the map compiled.

A SymbolicVectorSystem evaluates each of its expressions separately, with no common subexpressions, so
where phi would appear in several state equations it pays to compile in stages (the fast path does:
the memoryless measurement SourceSensor -> NavigationFunction as one system, the filter and the
integrator as another), so that phi is evaluated once per derivative evaluation.
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

import numpy as np
from pydrake.symbolic import (
    Expression,
    MakeVectorContinuousVariable,
    MakeVectorVariable,
    Variable,
)
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Context, Diagram
from pydrake.systems.primitives import SymbolicVectorSystem

__all__ = ["SymbolicForm", "compile_diagram", "initial_state", "symbolic_form", "symbolic_system"]


def initial_state(diagram: Diagram, context: Context | None = None) -> np.ndarray:
    """The (continuous or discrete) state after the diagram's initialization events."""
    context = diagram.CreateDefaultContext() if context is None else context.Clone()
    if diagram.num_input_ports() == 0:
        simulator = Simulator(diagram, context)
        simulator.Initialize()
    if context.num_discrete_state_groups():
        return _discrete_vector(context.get_discrete_state())
    return context.get_continuous_state_vector().CopyToVector()


def _discrete_vector(values) -> np.ndarray:
    """All groups of a DiscreteValues, concatenated."""
    return np.concatenate([values.get_vector(i).CopyToVector() for i in range(values.num_groups())])


@dataclasses.dataclass
class SymbolicForm:
    """The equations of a Diagram on symbolic time, state and input: what a SymbolicVectorSystem is made of."""

    time: Variable
    state: np.ndarray
    input: np.ndarray
    dynamics: list
    output: list
    x0: np.ndarray
    period: float

    def system(self, name: str) -> SymbolicVectorSystem:
        """The SymbolicVectorSystem of these equations."""
        # A SymbolicVectorSystem copies its symbolic Environment (one entry per variable) at every
        # evaluation: a stage that does not read time (a static source's measurement) does without it.
        everything = list(self.dynamics) + list(self.output)
        reads_time = any(_as_expression(v).GetVariables().include(self.time) for v in everything)
        system = SymbolicVectorSystem(
            time=self.time if reads_time else None, state=self.state, input=self.input, dynamics=self.dynamics,
            output=self.output, time_period=self.period,
        )
        system.set_name(name)
        return system


def symbolic_form(
    diagram: Diagram,
    outputs: Sequence[tuple[str, str]] | None = None,
    context: Context | None = None,
    input_size: int | None = None,
    stateless_period: float = 0.0,
) -> SymbolicForm:
    """The SymbolicForm of ``diagram`` (see ``symbolic_system``)."""
    context = diagram.CreateDefaultContext() if context is None else context
    x0 = initial_state(diagram, context)
    symbolic = diagram.ToSymbolic()
    sym_context = symbolic.CreateDefaultContext()
    sym_context.SetTimeStateAndParametersFrom(context)
    t = Variable("t")
    sym_context.SetTime(Expression(t))
    x, x0, period = _symbolic_state(diagram, context, sym_context, x0, stateless_period)
    u = np.array([], dtype=object)
    if symbolic.num_input_ports():
        n_in = symbolic.get_input_port(0).size()
        u = MakeVectorVariable(max(n_in, input_size or 0), "u")
        symbolic.get_input_port(0).FixValue(sym_context, [Expression(v) for v in u[:n_in]])
    dynamics = _dynamics(symbolic, context, sym_context)
    values = _outputs(symbolic, sym_context, outputs)
    return SymbolicForm(t, x, u, list(dynamics), values, x0, period)


def symbolic_system(
    diagram: Diagram,
    outputs: Sequence[tuple[str, str]] | None = None,
    context: Context | None = None,
    name: str | None = None,
    input_size: int | None = None,
    stateless_period: float = 0.0,
) -> tuple[SymbolicVectorSystem, np.ndarray]:
    """A SymbolicVectorSystem with the dynamics of ``diagram`` and its initial state.

    ``diagram`` has at most one (vector) input port, and either continuous state, or one periodic
    discrete update, or no state; no loggers. Its output is the concatenation of the ``outputs`` ports,
    given as (system name, port name), or the diagram's own output port 0 if ``outputs`` is None.
    A stateless diagram gets one constant continuous state (a SymbolicVectorSystem without state cannot
    stand in a Diagram), which costs one trivial equation; with ``stateless_period`` > 0 that state is
    discrete with this period (so a stateless stage adds no continuous state to a discrete Diagram).
    ``input_size`` widens the input port with
    unused trailing elements (to read the first elements of a wider signal without a Demultiplexer).
    """
    form = symbolic_form(diagram, outputs, context, input_size, stateless_period)
    return form.system(name or f"{diagram.get_name()}_compiled"), form.x0


def _symbolic_state(diagram, context, sym_context, x0, stateless_period):
    """(state variables set in ``sym_context``, initial state, discrete period or 0)."""
    if context.num_discrete_state_groups() > 0:
        x = MakeVectorContinuousVariable(len(x0), "x")  # "continuous" is the variable type, not the state kind
        i = 0
        for g in range(sym_context.num_discrete_state_groups()):
            n = sym_context.get_discrete_state(g).size()
            sym_context.SetDiscreteState(g, [Expression(v) for v in x[i : i + n]])
            i += n
        return x, x0, diagram.GetUniquePeriodicDiscreteUpdateAttribute().period_sec()
    if len(x0):
        x = MakeVectorContinuousVariable(len(x0), "x")
        sym_context.SetContinuousState([Expression(v) for v in x])
        return x, x0, 0.0
    return MakeVectorContinuousVariable(1, "unused"), np.zeros(1), stateless_period


def _dynamics(symbolic, context, sym_context):
    if context.num_discrete_state_groups() > 0:
        return _discrete_vector(symbolic.EvalUniquePeriodicDiscreteUpdate(sym_context))
    if context.num_continuous_states():
        return symbolic.EvalTimeDerivatives(sym_context).CopyToVector()
    return [Expression(0.0)]


def _outputs(symbolic, sym_context, outputs):
    if outputs is None:
        return list(symbolic.get_output_port(0).Eval(sym_context))
    values = []
    for system_name, port_name in outputs:
        sub = symbolic.GetSubsystemByName(system_name)
        values.extend(sub.GetOutputPort(port_name).Eval(sub.GetMyContextFromRoot(sym_context)))
    return values


def compile_diagram(diagram: Diagram, outputs: Sequence[tuple[str, str]], context: Context | None = None):
    """``symbolic_system`` of a closed Diagram (no inputs): the monolithic compiled loop."""
    return symbolic_system(diagram, outputs, context)


def _as_expression(value) -> Expression:
    """An Expression from an Expression, a Variable or a float (what a symbolic port may hold)."""
    return value if isinstance(value, Expression) else Expression(value)
