"""The fast path (the Diagram with its groups compiled into C++ SymbolicVectorSystems) is the same model as the modular Diagram."""

import dataclasses

import numpy as np
import pytest
from pydrake.systems.analysis import SimulatorConfig

from navesc_drake.config.esc import Paper, Sampled
from navesc_drake import simulate

pytestmark = pytest.mark.slow  # the whole module: a run of the full suite, not the fast tier


def tight(scenario):
    return dataclasses.replace(
        scenario, simulator=SimulatorConfig(integration_scheme="runge_kutta5", accuracy=1e-10, max_step_size=0.005)
    )


def test_fast_path_matches_the_modular_diagram_to_1e6(static_scenario):
    sc = tight(static_scenario)
    fast = simulate(sc, duration=20.0, implementation="fast")
    ref = simulate(sc, duration=20.0, implementation="modular")
    assert fast.t.shape == ref.t.shape
    assert np.abs(fast.p_hat - ref.p_hat).max() < 1e-6
    assert np.abs(fast.q - ref.q).max() < 1e-6
    assert np.abs(fast.phi - ref.phi).max() < 1e-6
    assert np.abs(fast.e - ref.e).max() < 1e-6
    assert np.hypot(*(fast.p_hat[-1] - fast.p_hat[0])) > 0.3  # it went somewhere


def test_noisy_fast_path_matches_the_modular_diagram(static_scenario):
    """With measurement noise the fast path keeps Drake's RandomSource (seeded through the Context) beside
    the compiled stages: the same samples as the modular Diagram, the same trajectory to 1e-6 m."""
    sc = tight(static_scenario)
    sc = dataclasses.replace(sc, source=dataclasses.replace(sc.source, noise_std=1e-3))
    a = simulate(sc, duration=10.0, implementation="fast")
    b = simulate(sc, duration=10.0, implementation="modular")
    assert a.summary["run"]["implementation"] == "fast" and b.summary["run"]["implementation"] == "modular"
    n = min(len(a.t), len(b.t))
    assert np.max(np.abs(a.p_hat[:n] - b.p_hat[:n])) < 1e-6
    assert np.max(np.abs(a.phi[:n] - b.phi[:n])) < 1e-6


def test_fast_path_is_the_default(static_scenario):
    r = simulate(static_scenario, duration=1.0)
    assert r.summary["run"]["implementation"] == "fast"


def test_discrete_fast_path_matches_the_modular_diagram(static_scenario):
    sc = dataclasses.replace(static_scenario, esc=dataclasses.replace(static_scenario.esc, loop=Sampled(10.0)))
    fast = simulate(sc, duration=10.0, implementation="fast")
    ref = simulate(sc, duration=10.0, implementation="modular")
    assert np.abs(fast.p_hat - ref.p_hat).max() < 1e-9
    assert np.abs(fast.q - ref.q).max() < 1e-9
    with pytest.raises(ValueError, match="implementation must be one of"):
        simulate(sc, duration=1.0, implementation="compiled")  # two ways through the house, no third


def test_moving_source_fast_path_matches_the_modular_diagram():
    """A moving source's measurement reads time (the compiled stage keeps its time variable; a static
    source's does without it): the fast path follows the modular Diagram to 1e-6 m."""
    from navesc_drake import load_scenario

    sc = tight(load_scenario("particle_moving"))
    fast = simulate(sc, duration=14.0, implementation="fast")  # the source starts moving at 10 s
    ref = simulate(sc, duration=14.0, implementation="modular")
    assert np.abs(fast.source[-1] - fast.source[0]).max() > 0.1  # the source did move
    assert np.abs(fast.p_hat - ref.p_hat).max() < 1e-6
    assert np.abs(fast.phi - ref.phi).max() < 1e-6


@pytest.mark.parametrize("sample_ratio,noise_std", [(0.0, 0.0), (10.0, 0.0), (0.0, 1e-3)])
def test_the_benchmarks_unlogged_diagram_integrates_the_same_state(static_scenario, sample_ratio, noise_std):
    """The benchmark times the compiled Diagram under Drake's Simulator alone (no runner, no log); its
    final p_hat, read from the Context, is the simulated run's on the same fixed steps to 1e-9 m."""
    from navesc_drake.analysis.benchmark import _build

    sc = dataclasses.replace(static_scenario, esc=dataclasses.replace(static_scenario.esc, loop=Sampled(sample_ratio) if sample_ratio else Paper()),
                             source=dataclasses.replace(static_scenario.source, noise_std=noise_std))
    config = SimulatorConfig(integration_scheme="runge_kutta5", max_step_size=0.005, use_error_control=False)
    sc = dataclasses.replace(sc, simulator=config)
    diagram, context, read = _build(sc, "fast")
    from pydrake.systems.analysis import ApplySimulatorConfig, Simulator

    simulator = Simulator(diagram, context)
    ApplySimulatorConfig(config, simulator)
    simulator.AdvanceTo(5.0)
    final = np.asarray(read(simulator.get_context()))
    ref = simulate(sc, duration=5.0)
    assert np.hypot(*(final - np.array(sc.start))) > 0.01
    assert np.abs(final - ref.p_hat[-1]).max() < 1e-9
