"""A Diagram of LeafSystems compiled group by group into C++ SymbolicVectorSystems, with the
Diagram's own wiring.

Each LeafSystem is converted with ``ToSymbolic()`` and its equations (time derivatives or periodic
discrete update, and every vector output port) are evaluated on symbolic time, state, inputs and
parameters: its ``LeafForm``. A group of LeafSystems becomes one SymbolicVectorSystem: the members'
inputs fed from inside the group are replaced by the expressions of their sources, the others become the
group's input, and the ports that other groups read become its output. The groups are then wired as the
original systems were (Multiplexer / Demultiplexer where a group reads or exports several ports).

Why groups: a SymbolicVectorSystem evaluates each expression on its own, with no common subexpressions,
so a quantity that several equations read is computed once per evaluation only if it crosses a group
boundary (Drake caches each output port). A measurement that several state equations read belongs in a
group of its own; grouping a filter, an integrator and a plant together costs nothing.

Leaves outside every group are either replaced (a factory makes a new system, e.g. Drake's RandomSource,
which has no symbolic form) or dropped (a system with abstract state whose effect a runner applies as
parameters of a compiled group). ``LeafForm``s also evaluate any output port on a whole logged trajectory
afterwards (``vectorize``).
"""

from __future__ import annotations

import dataclasses
from typing import Callable

import numpy as np
from pydrake.symbolic import Expression, MakeVectorContinuousVariable, Variable
from pydrake.systems.framework import Context, Diagram, DiagramBuilder, PortDataType
from pydrake.systems.primitives import (
    Demultiplexer,
    LogVectorOutput,
    Multiplexer,
    SymbolicVectorSystem,
    ZeroOrderHold,
)

from .shared import lift, node_count, shared_subexpressions

__all__ = ["CompiledGroups", "LeafForm", "MIN_SAVING", "compile_groups", "continuous_offset", "leaf_form"]

# The fewest expression nodes a lifting of shared subexpressions must save: the two systems more (and a
# Demultiplexer) cost about as much as evaluating 150 nodes (measured: Drake's quadrotor saves 554 nodes,
# 56 -> 46 us a derivative; the mecanum's base saves fewer and loses 1.5 us).
MIN_SAVING = 200


@dataclasses.dataclass
class LeafForm:
    """The equations of one LeafSystem on symbolic variables.

    ``inputs[i]``/``outputs[j]`` are None for abstract ports (and for an output that has no symbolic
    value); ``dynamics`` is empty for a stateless system; ``period`` is 0 for continuous state."""

    name: str
    state: list
    x0: np.ndarray
    period: float
    inputs: list
    outputs: list
    dynamics: list
    parameter: list

    def variables(self) -> list:
        """Its state, vector inputs and parameters, in that order (after time)."""
        return list(self.state) + [v for u in self.inputs if u is not None for v in u] + list(self.parameter)


def _state(system, context, sym_context, name):
    if context.num_discrete_state_groups():
        x0 = context.get_discrete_state_vector().CopyToVector()
        x = MakeVectorContinuousVariable(len(x0), f"{name}_x")
        sym_context.SetDiscreteState([Expression(v) for v in x])
        return list(x), x0, system.GetUniquePeriodicDiscreteUpdateAttribute().period_sec()
    x0 = context.get_continuous_state_vector().CopyToVector()
    x = MakeVectorContinuousVariable(len(x0), f"{name}_x") if len(x0) else []
    if len(x0):
        sym_context.SetContinuousState([Expression(v) for v in x])
    return list(x), x0, 0.0


def leaf_form(system, context: Context, time: Variable, parameters: Callable | None = None) -> LeafForm:
    """The LeafForm of ``system`` at the values (state, parameters) of its ``context``.

    Args:
        system: a LeafSystem that supports ToSymbolic.
        context: its own Context (``GetMyContextFromRoot``).
        time: the symbolic time shared by every form.
        parameters: optional ``parameters(symbolic_system, symbolic_context)`` that writes symbolic
            Variables into the converted Context's parameters and returns them.
    """
    name = system.get_name()
    sym = system.ToSymbolic()
    sym_context = sym.CreateDefaultContext()
    sym_context.SetTimeStateAndParametersFrom(context)
    sym_context.SetTime(Expression(time))
    x, x0, period = _state(system, context, sym_context, name)
    inputs = []
    for i in range(sym.num_input_ports()):
        port = sym.get_input_port(i)
        if port.get_data_type() != PortDataType.kVectorValued:
            inputs.append(None)
            continue
        u = MakeVectorContinuousVariable(port.size(), f"{name}_u{i}")
        port.FixValue(sym_context, [Expression(v) for v in u])
        inputs.append(list(u))
    p = [] if parameters is None else list(parameters(sym, sym_context))
    if period > 0:
        dynamics = list(sym.EvalUniquePeriodicDiscreteUpdate(sym_context).get_vector().CopyToVector())
    elif len(x):
        dynamics = list(sym.EvalTimeDerivatives(sym_context).CopyToVector())
    else:
        dynamics = []
    outputs = [_output(sym.get_output_port(j), sym_context) for j in range(sym.num_output_ports())]
    return LeafForm(name, x, x0, period, inputs, outputs, dynamics, p)


def _output(port, sym_context):
    if port.get_data_type() != PortDataType.kVectorValued:
        return None
    try:
        return [v if isinstance(v, Expression) else Expression(v) for v in port.Eval(sym_context)]
    except (RuntimeError, TypeError, ValueError):
        return None  # a port without a symbolic value (it is then never wired or logged)


@dataclasses.dataclass
class CompiledGroups:
    """The compiled Diagram and how its parts relate to the original LeafSystems."""

    diagram: Diagram
    time: Variable
    forms: dict  # leaf name -> LeafForm
    sources: dict  # (leaf name, input index) -> (leaf name, output index)
    built: dict  # group index -> what it became (_Group: its systems, ports, hold)
    groups: list  # member names per group
    replaced: dict  # leaf name -> the new system
    replaced_logs: dict  # leaf name -> the VectorLogSink of its output (at its own period)
    state_logs: dict  # discrete group index -> the VectorLogSink of its held state, at its period
    continuous_offset: dict  # leaf name -> offset of its state in the Diagram's continuous state vector
    x0: np.ndarray  # the Diagram's continuous state at t = 0
    discrete_x0: dict  # group index -> its discrete state at t = 0

    def group_of(self, leaf: str) -> int:
        """The index of the group that holds ``leaf``."""
        return next(g for g, members in enumerate(self.groups) if leaf in members)

    def state_slice(self, leaf: str) -> tuple[int | None, slice]:
        """Where ``leaf``'s state is: (None, its slice of the continuous state vector), or (the index of its
        discrete group, its slice of that group's held state)."""
        n = len(self.forms[leaf].state)
        if leaf in self.continuous_offset:
            i = self.continuous_offset[leaf]
            return None, slice(i, i + n)
        g = self.group_of(leaf)
        members = self.groups[g]
        i = sum(len(self.forms[m].state) for m in members[: members.index(leaf)])
        return g, slice(i, i + n)

    def parameter_systems(self, leaf: str) -> list:
        """The SymbolicVectorSystems that hold the parameters of ``leaf``'s group (each the same vector)."""
        return self.built[self.group_of(leaf)].parameterized


def _wiring(diagram: Diagram) -> dict:
    """{(leaf name, input index): (leaf name, output index)} of ``diagram``'s connections."""
    return {(si.get_name(), int(ii)): (so.get_name(), int(oo)) for (si, ii), (so, oo) in diagram.connection_map().items()}


def _substitute_group(members, forms, sources):
    """The group's expressions with in-group inputs substituted: (dynamics, {(leaf, port): output
    expressions}, [external (leaf, port) read, in order], {(leaf, input index): that external port})."""
    inside = set(members)
    external: list = []
    done: dict = {}

    def port_values(leaf, j):
        if (leaf, j) not in done:
            exprs = forms[leaf].outputs[j]
            read = {v.get_id() for e in exprs for v in e.GetVariables()}
            done[(leaf, j)] = [e.Substitute(substitutions(leaf, read)) for e in exprs]
        return done[(leaf, j)]

    def substitutions(leaf, read=None):
        """The in-group inputs of ``leaf`` replaced by their sources' expressions (for an output, only the
        inputs it reads, ``read``: an output of state alone, such as an integrator's, closes a loop
        inside a group without an algebraic cycle)."""
        subs = {}
        for i, u in enumerate(forms[leaf].inputs):
            if u is None or (leaf, i) not in sources:
                continue
            src = sources[(leaf, i)]
            if src[0] in inside:
                if read is not None and not any(v.get_id() in read for v in u):
                    continue
                values = port_values(*src)
            else:
                if src not in external:
                    external.append(src)
                values = None
            if values is not None:
                subs.update({v: e for v, e in zip(u, values)})
        return subs

    dynamics = []
    for leaf in members:
        subs = substitutions(leaf)
        dynamics += [e.Substitute(subs) if subs else e for e in forms[leaf].dynamics]
    return dynamics, port_values, external


@dataclasses.dataclass
class _Group:
    """What one group became: the systems that read its inputs, the one that outputs its ports, and for
    a discrete group the ZeroOrderHold that holds its state."""

    readers: list  # (system, the external (leaf, port) pairs it reads, ports read before them, after):
    #                its one input is [held state (discrete groups), before..., those ports..., after...]
    output: object  # the system whose output is the concatenation of ``ports``
    ports: list  # the exported (leaf, port) pairs, in output order
    hold: object = None  # ZeroOrderHold of a discrete group
    period: float = 0.0  # its update period
    parameterized: list = dataclasses.field(default_factory=list)  # the systems that hold the parameters
    port_of: dict = dataclasses.field(default_factory=dict)  # (leaf, port) -> OutputPort where the group
    #                                                           splits its output itself


def _input_variables(members, forms, sources, external):
    """(the group's input variables as one block (a list) per external port, and the substitution that
    aliases every member's variables for the same port to that block)."""
    # each member input read from outside the group: (its variables, the output port it reads)
    reads = [(u, src) for leaf in members for i, u in enumerate(forms[leaf].inputs)
             if u is not None and (src := sources.get((leaf, i))) is not None and src[0] not in members]
    seen = {}
    for u, src in reads:
        seen.setdefault(src, u)
    substitution = {v: Expression(w) for u, src in reads if seen[src] is not u for v, w in zip(u, seen[src])}
    return [list(seen[src]) for src in external], substitution


def _reads(exprs, external, blocks) -> list:
    """The external ports (with their variable blocks) that ``exprs`` read: a system whose expressions
    do not read a port is not wired to it, so evaluating its output never evaluates that port's source
    (a sampled controller's held outputs do not pull phi through the measurement)."""
    used = {v.get_id() for e in exprs for v in e.GetVariables()}
    return [(src, block) for src, block in zip(external, blocks) if any(v.get_id() in used for v in block)]


def _svs(name, time, state, inputs, params, dynamics, outputs, period=0.0):
    """A SymbolicVectorSystem (one constant continuous state if it has none: it needs one)."""
    if not state:
        state, dynamics, period = list(MakeVectorContinuousVariable(1, f"{name}_unused")), [Expression(0.0)], 0.0
    reads_time = any(e.GetVariables().include(time) for e in list(dynamics) + list(outputs))
    system = SymbolicVectorSystem(time=time if reads_time else None, state=state, input=inputs, parameter=params,
                                  dynamics=dynamics, output=outputs, time_period=period)
    system.set_name(name)
    return system


def _group_system(builder, members, forms, sources, exported, time) -> _Group:
    """Add one group's systems to ``builder``. A continuous (or stateless) group is one
    SymbolicVectorSystem. A discrete group x+ = f(x, u) is a stateless one computing f, a ZeroOrderHold
    sampling it every period (it holds x), and a stateless one computing the outputs from the held x: all
    in C++, and a derivative evaluation never computes f."""
    dynamics, port_values, external = _substitute_group(members, forms, sources)
    ports = [(leaf, j) for (leaf, j) in exported if leaf in members]
    out_exprs = [e for leaf, j in ports for e in port_values(leaf, j)]
    blocks, alias = _input_variables(members, forms, sources, external)
    inputs = [v for block in blocks for v in block]
    if alias:
        dynamics = [e.Substitute(alias) for e in dynamics]
        out_exprs = [e.Substitute(alias) for e in out_exprs]
    state = [v for leaf in members for v in forms[leaf].state]
    periods = {forms[leaf].period for leaf in members if forms[leaf].state}
    if len(periods) > 1:
        raise ValueError(f"group {members} mixes continuous and discrete state")
    period = periods.pop() if periods else 0.0
    params = [v for leaf in members for v in forms[leaf].parameter]
    name = "compiled_" + "_".join(members)
    if period == 0.0:
        lifted = _lift_shared(builder, name, time, state, inputs, params, dynamics, out_exprs, external, blocks,
                              ports, forms)
        if lifted is not None:
            return lifted
        system = builder.AddSystem(_svs(name, time, state, inputs, params, dynamics, out_exprs))
        return _Group([(system, external, [], [])], system, ports, parameterized=[system] if params else [])
    update = builder.AddSystem(_svs(name + "_update", time, [], state + inputs, params, [], dynamics))
    hold = builder.AddSystem(ZeroOrderHold(period, len(state)))
    hold.set_name(name + "_state")
    builder.Connect(update.get_output_port(), hold.get_input_port())
    readers = [(update, external, [], [])]
    output = None
    if ports:  # the held outputs read only the ports they use (often none: state and time alone)
        used = _reads(out_exprs, external, blocks)
        output = builder.AddSystem(_svs(name, time, [], state + [v for _, b in used for v in b], params, [],
                                        out_exprs))
        readers.append((output, [src for src, _ in used], [], []))
    return _Group(readers, output, ports, hold, period, [r for r, *_ in readers] if params else [])


def _lift_shared(builder, name, time, state, inputs, params, dynamics, out_exprs, external, blocks, ports, forms):
    """A continuous group whose state equations repeat large subexpressions, as two systems: a stateless
    one computing the shared values w once from the state and the inputs, and the group itself, whose
    state equations read w. The group outputs its ports and then its state, which the first reads; that
    needs ports of state and time alone (no loop through w). None otherwise, and where lifting saves less
    than a quarter of the equations' nodes, or ``MIN_SAVING``."""
    own = {v.get_id() for v in inputs}
    if not state or any(v.get_id() in own for e in out_exprs for v in e.GetVariables()):
        return None
    found = shared_subexpressions(dynamics)
    if not found:
        return None
    w = list(MakeVectorContinuousVariable(len(found), f"{name}_w"))
    lifted = lift(dynamics, found, w)
    before, after = node_count(dynamics), node_count(lifted) + node_count(found)
    if before - after < max(MIN_SAVING, before // 4):
        return None
    used = _reads(found, external, blocks)
    shared = builder.AddSystem(_svs(name + "_shared", time, [], list(state) + [v for _, b in used for v in b],
                                    params, [], found))
    tail = [Expression(v) for v in state]
    system = builder.AddSystem(_svs(name, time, state, inputs + w, params, lifted, list(out_exprs) + tail))
    sizes = [len(forms[leaf].outputs[j]) for leaf, j in ports] + [len(state)]
    demux = builder.AddSystem(Demultiplexer(sizes))
    builder.Connect(system.get_output_port(), demux.get_input_port(0))
    readers = [(system, external, [], [shared.get_output_port()]),
               (shared, [src for src, _ in used], [demux.get_output_port(len(ports))], [])]
    return _Group(readers, system, ports, parameterized=[system, shared] if params else [],
                  port_of={port: demux.get_output_port(k) for k, port in enumerate(ports)})


def _exported(groups, sources):
    """The output ports that another group reads, in a fixed order."""
    where = {leaf: g for g, members in enumerate(groups) for leaf in members}
    out = []
    for (leaf, _), src in sorted(sources.items()):
        if src[0] in where and where[leaf] != where[src[0]] and src not in out:
            out.append(src)
    return out


def compile_groups(diagram: Diagram, context: Context, groups: list, replace: dict | None = None,
                   parameters: dict | None = None) -> CompiledGroups:
    """Compile the LeafSystems of ``diagram`` named in ``groups`` (a list of lists of names), one
    SymbolicVectorSystem per group, wired as in ``diagram``.

    Args:
        diagram: a Diagram without exported ports.
        context: a Context of it (the states and parameters compiled, e.g. after initialization).
        groups: the partition of the compiled leaves.
        replace: {leaf name: (factory, log period)} for leaves rebuilt as they are (sources without
            symbolic form); with a log period > 0 their output is logged at it.
        parameters: {leaf name: hook} passed to ``leaf_form`` for leaves with symbolic parameters.
    Every other leaf is dropped: none of its vector outputs may be read by a compiled one.
    """
    replace, parameters = replace or {}, parameters or {}
    time = Variable("t")
    members = [name for g in groups for name in g]
    forms = {}
    for name in members:
        system = diagram.GetSubsystemByName(name)
        forms[name] = leaf_form(system, system.GetMyContextFromRoot(context), time, parameters.get(name))
    sources = {k: v for k, v in _wiring(diagram).items() if k[0] in forms and (v[0] in forms or v[0] in replace)}
    _check_dropped(diagram, forms, replace)
    exported = _exported(groups, sources)
    builder = DiagramBuilder()
    new = {name: builder.AddNamedSystem(name, make()) for name, (make, _) in replace.items()}
    replaced_logs = {name: LogVectorOutput(new[name].get_output_port(0), builder, period)
                     for name, (_, period) in replace.items() if period}
    built = {g: _group_system(builder, group, forms, sources, exported, time) for g, group in enumerate(groups)}
    out_port = _group_outputs(builder, built, forms)
    for name, system in new.items():
        for j in range(system.num_output_ports()):
            out_port[(name, j)] = system.get_output_port(j)
    for group in built.values():
        held = [group.hold.get_output_port()] if group.hold is not None else []
        for reader, reads, before, after in group.readers:
            _connect_inputs(builder, reader, held + before + [out_port[src] for src in reads] + after)
    state_logs = {g: LogVectorOutput(group.hold.get_output_port(), builder, group.period)
                  for g, group in built.items() if group.hold is not None}
    compiled = builder.Build()
    compiled.set_name(f"{diagram.get_name()}_compiled")
    offsets, x0 = _offsets(compiled, built, groups, forms)
    discrete = {g: np.concatenate([forms[m].x0 for m in groups[g] if len(forms[m].state)])
                for g, group in built.items() if group.hold is not None}
    return CompiledGroups(compiled, time, forms, sources, built, groups, new, replaced_logs, state_logs, offsets,
                          x0, discrete)


def _check_dropped(diagram, forms, replace):
    for (si, ii), (so, oo) in diagram.connection_map().items():
        if si.get_name() in forms and so.get_name() not in forms and so.get_name() not in replace:
            if si.get_input_port(ii).get_data_type() == PortDataType.kVectorValued:
                raise ValueError(f"{si.get_name()} reads {so.get_name()}, which is neither compiled nor replaced")


def _group_outputs(builder, built, forms):
    """{(leaf, output index): OutputPort} of every exported port, through a Demultiplexer where a group
    outputs several."""
    out = {}
    for group in built.values():
        if group.port_of:
            out.update(group.port_of)
            continue
        if not group.ports:
            continue
        sizes = [len(forms[leaf].outputs[j]) for leaf, j in group.ports]
        if len(sizes) == 1:
            out[group.ports[0]] = group.output.get_output_port()
            continue
        demux = builder.AddSystem(Demultiplexer(sizes))
        builder.Connect(group.output.get_output_port(), demux.get_input_port(0))
        for k, port in enumerate(group.ports):
            out[port] = demux.get_output_port(k)
    return out


def _connect_inputs(builder, system, sources) -> None:
    if not sources:
        return
    if len(sources) == 1:
        builder.Connect(sources[0], system.get_input_port())
        return
    mux = builder.AddSystem(Multiplexer([s.size() for s in sources]))
    for k, s in enumerate(sources):
        builder.Connect(s, mux.get_input_port(k))
    builder.Connect(mux.get_output_port(0), system.get_input_port())


def continuous_offset(diagram: Diagram, name: str) -> int:
    """Where the continuous state of the subsystem ``name`` starts in ``diagram``'s continuous state."""
    offset = 0
    for system in diagram.GetSystems():
        if system.get_name() == name:
            return offset
        if isinstance(system, Diagram):
            try:
                return offset + continuous_offset(system, name)
            except KeyError:
                pass
        offset += system.num_continuous_states()
    raise KeyError(f"no subsystem {name!r} in {diagram.get_name()!r}")


def _offsets(compiled, built, groups, forms):
    """Where each leaf of a continuous group keeps its state in the compiled Diagram's continuous state
    vector, and that vector at t = 0 (the constant states of stateless systems at 0)."""
    offsets, x0 = {}, np.zeros(compiled.num_continuous_states())
    for g, group in built.items():
        if group.hold is not None:
            continue
        j = continuous_offset(compiled, group.output.get_name())
        for m in groups[g]:
            offsets[m] = j
            x0[j : j + len(forms[m].state)] = forms[m].x0
            j += len(forms[m].state)
    return offsets, x0
