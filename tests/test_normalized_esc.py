"""The non-stalling ESC (esc.loop: normalized) and safe failure (particle_collision)."""

import dataclasses
import json
import math

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from navesc_drake.config.esc import Normalized
from navesc_drake.model.averaging import averaged_matrix
from navesc_drake.systems import AveragedModel
from navesc_drake.model.navigation import grad_phi_at
from navesc_drake.model.averaging import default_s0
from navesc_drake.config.loading import load_scenario
from navesc_drake.sim.simulation import simulate, simulate_side_by_side

pytestmark = pytest.mark.slow  # the whole module: a run of the full suite, not the fast tier


@pytest.fixture(scope="module")
def stall_runs():
    """The same random world (seed 5, rounded) with the paper's loop and the normalized loop."""
    return simulate(load_scenario("particle_random_stall")), simulate(load_scenario("particle_random_normalized"))


def test_paper_loop_stalls_where_phi_is_flat(stall_runs):
    paper, _ = stall_runs
    sc = paper.scenario
    g = np.hypot(*grad_phi_at(sc.make_obstacle_map(), sc.make_source_field(), *sc.start))
    assert g < 2e-3  # |grad phi| at the start
    assert not paper.summary["reached"]
    assert np.linalg.norm(paper.p_hat[-1] - np.array(sc.start)) < 0.2  # it never left the start


def test_normalized_loop_reaches_in_the_same_world(stall_runs):
    _, norm = stall_runs
    s = norm.summary
    assert s["reached"] and s["time_to_reach_s"] < 120.0 and s["final_error_m"] < 0.005
    assert not s["collided"] and s["min_clearance_m"] > 0.2
    # its averaged speed stays near the cap V = 0.1 m/s: over any 2 dither periods |p_hat| moves <= V t (1 + 10 %)
    n = int(round(2 * (2 * math.pi / 40.0) / norm.scenario.log_period))
    step = np.linalg.norm(norm.p_hat[n:] - norm.p_hat[:-n], axis=1) / (norm.t[n:] - norm.t[:-n])
    assert step.max() <= 0.1 * 1.1


def test_new_systems_are_scalar_generic():
    """LogBarrier and NormalizedDemodulatorIntegrator convert to AutoDiffXd and Expression; the AutoDiffXd
    derivative of psi is 1 / (1 - phi + delta), the offset shifts psi alone, and the integrator's
    s' = omega_l (e^2 - s)."""
    from pydrake.autodiffutils import AutoDiffXd
    from pydrake.symbolic import Variable, Expression

    from navesc_drake.model.log_barrier import DELTA
    from navesc_drake.systems import LogBarrier
    from navesc_drake.systems import NormalizedDemodulatorIntegrator

    lb = LogBarrier().ToAutoDiffXd()
    ctx = lb.CreateDefaultContext()
    lb.GetInputPort("phi").FixValue(ctx, [AutoDiffXd(0.9, [1.0])])
    lb.GetInputPort("offset").FixValue(ctx, [AutoDiffXd(0.25, [0.0])])
    lb.GetInputPort("grad_phi").FixValue(ctx, [AutoDiffXd(0.3, [0.0]), AutoDiffXd(-0.1, [0.0])])
    psi = lb.GetOutputPort("psi").Eval(ctx)[0]
    assert psi.value() == pytest.approx(-math.log(0.1 + DELTA) - 0.25)
    assert psi.derivatives()[0] == pytest.approx(1.0 / (0.1 + DELTA))
    grad_psi = lb.GetOutputPort("grad_psi").Eval(ctx)
    assert grad_psi[0].value() == pytest.approx(0.3 / (0.1 + DELTA))  # the offset leaves the gradient
    nd = NormalizedDemodulatorIntegrator(40.0, 0.07, -10.0, 0.1, 4.0, (0.0, 2.5), s0=0.2).ToSymbolic()
    ctx = nd.CreateDefaultContext()
    e = Variable("e")
    nd.GetInputPort("e").FixValue(ctx, [Expression(e)])
    sdot = nd.EvalTimeDerivatives(ctx).CopyToVector()[2]
    assert sdot.Evaluate({e: 0.5}) == pytest.approx(4.0 * (0.25 - 0.2))


def _averaged_derivative(model, g, s=None):
    builder = DiagramBuilder()
    m = builder.AddSystem(model)
    src = builder.AddSystem(ConstantVectorSource(np.asarray(g, dtype=float)))
    builder.Connect(src.get_output_port(), m.get_input_port())
    d = builder.Build()
    ctx = d.CreateDefaultContext()
    if s is not None:
        x = ctx.get_continuous_state_vector().CopyToVector()
        x[2] = s
        ctx.SetContinuousState(x)
    return d.EvalTimeDerivatives(ctx).CopyToVector()


@pytest.mark.parametrize("g", [(1e-3, 0.0), (0.3, -0.2), (-4.0, 7.0)])
def test_averaged_normalized_field_is_a_positive_multiple_of_the_papers(g):
    """p_av' = K [I + (h/omega) J] g / sqrt(1 + C^2 s / (2 V^2)): the paper's averaged vector field (the
    skew term included) times a positive scalar, so the paper's invariance argument carries over; at the
    e^2 filter's equilibrium s = (alpha |H|)^2 |g|^2 / 2 the speed is |v| / sqrt(1 + |v|^2 / V^2) <= V."""
    omega, alpha, C, h, V = 40.0, 0.07, -10.0, 20.0, 0.1
    paper = averaged_matrix(omega, alpha, C, h) @ np.array(g)
    s_eq = 0.5 * alpha**2 * omega**2 / (omega**2 + h**2) * np.dot(g, g)
    for s in (s_eq, default_s0(alpha)):
        d = _averaged_derivative(AveragedModel(omega, alpha, C, h, speed=V), g, s)
        v = d[:2]
        assert abs(v[0] * paper[1] - v[1] * paper[0]) <= 1e-12 * np.linalg.norm(paper) ** 2
        assert np.dot(v, paper) > 0
    d = _averaged_derivative(AveragedModel(omega, alpha, C, h, speed=V), g, s_eq)
    speed = np.linalg.norm(paper)
    assert np.linalg.norm(d[:2]) == pytest.approx(speed / math.sqrt(1 + (speed / V) ** 2), rel=1e-12)
    assert d[2] == pytest.approx(0.0, abs=1e-15)


def test_normalized_loop_follows_its_averaged_model():
    """The true normalized loop stays within 2 cm of its averaged model over 40 s on particle_static
    (measured 1.9 cm; the paper's loop: 2.1 mm, it moves slower), and closer for a faster dither
    (omega, h doubled, h/omega fixed so the averaged model is the same: measured 1.3 cm). The part that does
    not shrink with omega is of order alpha^2: the Hessian term of e enters the e^2 estimate s, which the
    first-order averaged model leaves out."""
    sc = load_scenario("particle_static")
    sc.esc = dataclasses.replace(sc.esc, loop=Normalized())
    devs = []
    for factor in (1.0, 2.0):
        s2 = dataclasses.replace(sc, esc=dataclasses.replace(sc.esc, omega=40.0 * factor, h=20.0 * factor))
        r = simulate_side_by_side(s2, duration=40.0)
        devs.append(float(np.max(r.deviation)))
    assert devs[0] < 0.02
    assert devs[1] < 0.8 * devs[0]


def test_normalized_fast_path_equals_the_modular_diagram():
    sc = load_scenario("particle_random_normalized")
    sc.simulator.accuracy = 1e-9
    a = simulate(sc, duration=15.0, implementation="fast")
    b = simulate(sc, duration=15.0, implementation="modular")
    assert a.summary["run"]["implementation"] == "fast"
    n = min(len(a.t), len(b.t))
    assert np.max(np.abs(a.p_hat[:n] - b.p_hat[:n])) < 1e-6
    assert np.max(np.abs(a.phi[:n] - b.phi[:n])) < 1e-6  # phi recovered from psi on the fast path


def _averaged_path(sc, duration):
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.primitives import LogVectorOutput

    from navesc_drake.wiring.averaged import add_averaged_model

    builder = DiagramBuilder()
    loop = add_averaged_model(builder, sc)
    log = LogVectorOutput(loop.model.GetOutputPort("p_av"), builder, 0.05)
    d = builder.Build()
    sim = Simulator(d)
    sim.get_mutable_integrator().set_target_accuracy(1e-8)
    sim.AdvanceTo(duration)
    return log.FindLog(sim.get_context()).data().T


def test_normalized_path_is_the_papers_averaged_path_reparametrised():
    """Where neither loop stalls, the normalized averaged path traces the paper's averaged path (both are
    integral curves of the same direction field): same end, every point of one within 2 mm of the other."""
    sc = load_scenario("particle_static")
    a = _averaged_path(sc, 150.0)
    sc.esc = dataclasses.replace(sc.esc, loop=Normalized())
    b = _averaged_path(sc, 150.0)
    p, s0, s1 = a[::5, None, :], b[None, :-1, :], b[None, 1:, :]  # points of a, segments of b
    seg = s1 - s0
    u = np.clip(np.sum((p - s0) * seg, axis=2) / np.maximum(np.sum(seg * seg, axis=2), 1e-300), 0.0, 1.0)
    d = np.min(np.linalg.norm(p - (s0 + u[..., None] * seg), axis=2), axis=1)
    assert d.max() < 2e-3
    assert np.linalg.norm(a[-1] - b[-1]) < 1e-3


def test_collision_scenario_stops_at_the_contact(tmp_path):
    from navesc_drake.app.cli import main

    assert main(["run", "particle_collision", "--out", str(tmp_path / "c"), "--quiet"]) == 0
    s = json.loads((tmp_path / "c" / "summary.json").read_text())
    assert s["collided"] and s["status"] == "collided"
    assert 0.005 < s["stop_time_s"] < 0.02
    x, y = s["stop_position"]
    assert math.hypot(x - 1.0, y - 0.7) == pytest.approx(0.25, abs=1e-5)  # on the obstacle at (1.0, 0.7)
    assert s["run"]["implementation"] == "fast" and "fallback" not in s["run"]  # the fast path placed it
    from navesc_drake import simulate
    from navesc_drake.config.loading import load_scenario

    modular = simulate(load_scenario("particle_collision"), implementation="modular").summary
    # the same contact: C = 3000 makes the two integrations differ by ~1e-5 m at 1e-7 accuracy
    assert abs(modular["stop_time_s"] - s["stop_time_s"]) < 1e-5
    rows = np.loadtxt(tmp_path / "c" / "trajectory.csv", delimiter=",", skiprows=1)
    assert np.all(np.isfinite(rows)) and rows[-1, 0] == pytest.approx(s["stop_time_s"])
