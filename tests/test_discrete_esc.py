"""The discretised ESC of the paper's robot runs (omega_s = sample_ratio * omega)."""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from navesc_drake.config.esc import Paper, Sampled
from navesc_drake import simulate
from navesc_drake.systems import DiscreteHighPassFilter


def with_ratio(scenario, ratio):
    return dataclasses.replace(scenario, esc=dataclasses.replace(scenario.esc, loop=Sampled(float(ratio)) if ratio else Paper()))


def test_discrete_filter_is_the_exact_zoh_discretisation():
    """A constant input step: eta[n] = y - (y - eta0) exp(-h n T_s) exactly (the continuous filter's samples)."""
    h, Ts = 20.0, 2 * math.pi / 400
    builder = DiagramBuilder()
    src = builder.AddSystem(ConstantVectorSource([1.0]))
    f = builder.AddSystem(DiscreteHighPassFilter(h, Ts, initialize_from_input=False))
    builder.Connect(src.get_output_port(0), f.GetInputPort("y"))
    d = builder.Build()
    sim = Simulator(d)
    ctx = f.GetMyContextFromRoot(sim.get_mutable_context())
    sim.AdvanceTo(10 * Ts + 1e-9)
    eta = ctx.get_discrete_state_vector()[0]
    assert eta == pytest.approx(1.0 - math.exp(-h * 11 * Ts), rel=1e-12)  # updates at t = 0, Ts, ..., 10 Ts


@pytest.mark.slow
def test_discrete_esc_reaches_the_source_collision_free(static_scenario):
    r = simulate(with_ratio(static_scenario, 10))
    assert r.summary["reached"] and r.summary["final_error_m"] < 0.05
    assert r.summary["min_clearance_m"] > 0 and not r.summary["collided"]


def test_particle_follows_the_held_reference(static_scenario):
    """The held command moves the particle along r[n] + (t - t_n) v[n], so it is at p_hat + alpha z at every
    sample: the plant's integrated q equals the integrator's reference output at all times."""
    from navesc_drake.wiring.esc_loop import add_esc_loop

    sc = with_ratio(static_scenario, 10)
    builder = DiagramBuilder()
    loop = add_esc_loop(builder, sc)
    q_log = LogVectorOutput(loop.plant.q, builder, 0.003)
    r_log = LogVectorOutput(loop.esc.GetOutputPort("reference"), builder, 0.003)
    sim = Simulator(builder.Build())
    sim.AdvanceTo(5.0)
    q = q_log.FindLog(sim.get_context()).data()
    r = r_log.FindLog(sim.get_context()).data()
    assert q.shape[1] > 1000
    assert np.abs(q - r).max() < 1e-9
    assert np.hypot(*(q[:, -1] - q[:, 0])) > 0.05


@pytest.mark.slow
def test_discrete_path_approaches_the_continuous_one_as_the_ratio_grows(static_scenario):
    cont = simulate(static_scenario, duration=60.0)
    devs = []
    for ratio in (10, 20, 50, 100):
        r = simulate(with_ratio(static_scenario, ratio), duration=60.0)
        devs.append(np.abs(r.p_hat - cont.p_hat).max())
    assert all(a > b for a, b in zip(devs, devs[1:])), devs
    # forward-Euler sampling: the deviation falls as 1 / ratio
    slope = np.polyfit(np.log([10, 20, 50, 100]), np.log(devs), 1)[0]
    assert -1.3 < slope < -0.7, (slope, devs)


@pytest.mark.slow
def test_continuous_and_discrete_side_by_side_in_one_diagram(static_scenario):
    """Both loops in one Diagram give the same trajectories as each run alone."""
    from navesc_drake.wiring.diagrams import build_continuous_and_discrete
    from navesc_drake.sim.simulation import simulate_continuous_and_discrete

    d = build_continuous_and_discrete(static_scenario).diagram
    names = {s.get_name() for s in d.GetSystems()}
    assert {"continuous_high_pass_filter", "discrete_high_pass_filter", "continuous_particle", "discrete_particle"} <= names
    cont, disc = simulate_continuous_and_discrete(static_scenario, 10.0, duration=10.0)
    alone_c = simulate(static_scenario, duration=10.0)
    alone_d = simulate(with_ratio(static_scenario, 10), duration=10.0)
    assert np.abs(cont.p_hat - alone_c.p_hat).max() < 1e-5
    assert np.abs(disc.p_hat - alone_d.p_hat).max() < 1e-5
    assert np.abs(cont.p_hat - disc.p_hat).max() > 1e-3  # they do differ
