"""The compiler on Diagrams of its own (Drake-generic): common subexpressions lifted out of a group."""

import numpy as np
import pytest
from pydrake.symbolic import Expression, MakeVectorContinuousVariable, Variable, cos, sin
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, SymbolicVectorSystem

from navesc_drake.compiler.groups import MIN_SAVING, compile_groups
from navesc_drake.compiler.shared import lift, node_count, shared_subexpressions


def _big(x, terms: int = 30):
    """A subexpression of some size: sum_k sin(k x0 + x1) cos(x1 - k x0) / k."""
    return sum(sin(k * x[0] + x[1]) * cos(x[1] - k * x[0]) / k for k in range(1, terms + 1))


def test_the_largest_repeated_subexpressions_are_found_and_lifting_keeps_the_values():
    x = [Variable("x0"), Variable("x1")]
    g = _big(x, 5)
    exprs = [g * x[0] + 1.0, (g + x[1]) * sin(g), Expression(x[1])]
    found = shared_subexpressions(exprs)
    assert len(found) == 1 and found[0].EqualTo(g)  # the parts of g repeat only inside it
    assert node_count([g]) > 8 and node_count(exprs) > 3 * node_count([g])
    w = Variable("w")
    lifted = lift(exprs, found, [w])
    assert node_count(lifted) < node_count(exprs) - 2 * node_count([g]) + 3
    rng = np.random.default_rng(0)
    for _ in range(5):
        a, b = rng.normal(size=2)
        env = {x[0]: a, x[1]: b}
        gv = g.Evaluate(env)
        for e, f in zip(exprs, lifted):
            assert f.Evaluate({**env, w: gv}) == pytest.approx(e.Evaluate(env), rel=1e-14, abs=1e-14)


def test_nothing_is_lifted_from_expressions_without_repetition():
    x = [Variable("x0"), Variable("x1")]
    assert shared_subexpressions([sin(x[0]) * x[1] + cos(x[1]), x[0] * x[0] - 3.0]) == []


def _leaf(shared: bool):
    """x_i' = -x_i + 0.01 u (i + 1) big(x) for i = 1..3 (``shared``), or for i = 1 alone."""
    x = MakeVectorContinuousVariable(3, "leaf_x")
    u = MakeVectorContinuousVariable(1, "leaf_u")
    g = _big(x)
    dynamics = [-x[i] + (u[0] * g * (i + 1) * 1e-2 if shared or i == 0 else 0.0) for i in range(3)]
    return SymbolicVectorSystem(state=x, input=u, dynamics=dynamics, output=x)


def _diagram(shared):
    builder = DiagramBuilder()
    source = builder.AddNamedSystem("source", ConstantVectorSource([0.7]))
    leaf = builder.AddNamedSystem("leaf", _leaf(shared))
    builder.Connect(source.get_output_port(), leaf.get_input_port())
    return builder.Build()


@pytest.mark.parametrize("shared", [False, True])
def test_a_group_repeating_a_large_subexpression_computes_it_once_and_integrates_the_same(shared):
    diagram = _diagram(shared)
    context = diagram.CreateDefaultContext()
    x0 = np.array([0.3, -0.2, 0.5])
    diagram.GetSubsystemByName("leaf").GetMyMutableContextFromRoot(context).SetContinuousState(x0)
    compiled = compile_groups(diagram, context, [["source"], ["leaf"]])
    names = [s.get_name() for s in compiled.diagram.GetSystems()]
    lifted = any(n.endswith("_shared") for n in names)
    assert lifted == shared and 2 * node_count([_big(MakeVectorContinuousVariable(3, "leaf_x"))]) > MIN_SAVING

    def run(d, x_init, where):
        c = d.CreateDefaultContext()
        c.SetContinuousState(np.concatenate([np.zeros(where), x_init]) if where else x_init)
        sim = Simulator(d, c)
        sim.get_mutable_integrator().set_target_accuracy(1e-10)
        sim.AdvanceTo(2.0)
        return c.get_continuous_state_vector().CopyToVector()

    offset = compiled.continuous_offset["leaf"]
    n = compiled.diagram.num_continuous_states()
    xc = np.zeros(n)
    xc[offset : offset + 3] = x0
    final = run(compiled.diagram, xc, 0)[offset : offset + 3]
    assert np.abs(final - run(diagram, x0, 0)).max() < 1e-12


def test_a_lifted_subexpression_reading_an_input_and_a_parameter_is_wired_and_parameterised():
    """The shared values read the group's input and a symbolic parameter: the shared system is fed the
    state and that input, holds the parameter too, and a parameter written through ``parameter_systems``
    reaches both (the run equals the original's with the same parameter, to 1e-12)."""
    x = MakeVectorContinuousVariable(3, "leaf_x")
    u = MakeVectorContinuousVariable(1, "leaf_u")
    theta = MakeVectorContinuousVariable(1, "leaf_p")
    g = sin(_big(x) * (u[0] + theta[0]))  # one node: the shared value reads the input and the parameter
    leaf = SymbolicVectorSystem(state=x, input=u, parameter=theta, output=x,
                                dynamics=[-x[i] + 1e-2 * (i + 1) * g for i in range(3)])
    builder = DiagramBuilder()
    source = builder.AddNamedSystem("source", ConstantVectorSource([0.7]))
    builder.AddNamedSystem("leaf", leaf)
    builder.Connect(source.get_output_port(), leaf.get_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    x0 = np.array([0.3, -0.2, 0.5])
    leaf.GetMyMutableContextFromRoot(context).SetContinuousState(x0)

    def hook(sym, sym_context):
        v = MakeVectorContinuousVariable(1, "leaf_theta")
        sym_context.get_mutable_numeric_parameter(0).SetFromVector([Expression(v[0])])
        return list(v)

    compiled = compile_groups(diagram, context, [["source"], ["leaf"]], parameters={"leaf": hook})
    shared = [s for s in compiled.diagram.GetSystems() if s.get_name().endswith("_shared")]
    assert len(shared) == 1 and shared[0].get_input_port().size() == 3 + 1  # the state, then u
    holders = compiled.parameter_systems("leaf")
    assert shared[0] in holders and len(holders) == 2

    def final(d, c):
        sim = Simulator(d, c)
        sim.get_mutable_integrator().set_target_accuracy(1e-10)
        sim.AdvanceTo(2.0)
        return c

    c = diagram.CreateDefaultContext()
    leaf.GetMyMutableContextFromRoot(c).SetContinuousState(x0)
    leaf.GetMyMutableContextFromRoot(c).get_mutable_numeric_parameter(0).SetFromVector([0.8])
    expected = leaf.GetMyContextFromRoot(final(diagram, c)).get_continuous_state_vector().CopyToVector()
    cc = compiled.diagram.CreateDefaultContext()
    cc.SetContinuousState(compiled.x0)
    for system in holders:
        system.GetMyMutableContextFromRoot(cc).get_mutable_numeric_parameter(0).SetFromVector([0.8])
    offset = compiled.continuous_offset["leaf"]
    got = final(compiled.diagram, cc).get_continuous_state_vector().CopyToVector()[offset : offset + 3]
    assert np.abs(got - expected).max() < 1e-12 and np.abs(expected - x0).max() > 0.1
