"""The sensor models of ``source.sensor`` (sample-and-hold, quantisation, dropouts, latency): each one's closed
form, their YAML and its refusals, the Diagram without them unchanged, and the compiled and modular paths
of a loop with them agreeing to 1e-6 m."""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.symbolic import Expression, Variable
from pydrake.systems.analysis import Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from navesc_drake import ScenarioError, simulate
from navesc_drake.config.esc import Sampled
from navesc_drake.config.loading import load_scenario, parse_scenario
from navesc_drake.config.sensors import Dropout, Latency, Quantized, SampleHold
from navesc_drake.model.sensor_models import LCG_M, dropout_draw, dropout_kept, dropout_next, dropout_state, quantize
from navesc_drake.systems.sensing.dropout import Dropout as DropoutSystem
from navesc_drake.systems.sensing.latency import Latency as LatencySystem
from navesc_drake.systems.sensing.quantizer import Quantizer
from navesc_drake.systems.sensing.sample_hold import SampleHold as SampleHoldSystem
from navesc_drake.sim.simulation import implementation_for
from navesc_drake.wiring.diagrams import build_diagram
from navesc_drake.wiring.names import System

T = 0.01  # the sample period of these tests [s]
SLOPE = 3.0  # the ramp y(t) = SLOPE t + 1 that the held models read


def _ramp(t):
    return SLOPE * t + 1.0


def _chain(*systems):
    """ramp -> systems in series; returns out(i, t): stage i's output at t (advancing the simulator to t)."""
    b = DiagramBuilder()
    src = b.AddSystem(TrajectorySource(PiecewisePolynomial.FirstOrderHold([0.0, 100.0], [[_ramp(0.0), _ramp(100.0)]])))
    port = src.get_output_port()
    added = []
    for s in systems:
        s = b.AddSystem(s)
        b.Connect(port, s.get_input_port())
        port, added = s.get_output_port(), added + [s]
    sim = Simulator(b.Build())
    sim.Initialize()

    def out(i, t):
        sim.AdvanceTo(t)
        s = added[i]
        return float(s.get_output_port().Eval(s.GetMyContextFromRoot(sim.get_context()))[0])
    return out


def test_quantizer_rounds_to_the_nearest_step():
    for step, y, want in [(1.0, -52.4, -52.0), (1.0, -52.6, -53.0), (1.0, -52.5, -52.0), (0.5, 0.74, 0.5),
                          (0.5, 0.76, 1.0), (2.0, 3.0, 4.0), (0.1, -0.04, 0.0)]:
        b = DiagramBuilder()
        c = b.AddSystem(ConstantVectorSource([y]))
        q = b.AddSystem(Quantizer(step))
        b.Connect(c.get_output_port(), q.get_input_port())
        d = b.Build()
        assert q.get_output_port().Eval(q.GetMyContextFromRoot(d.CreateDefaultContext()))[0] == pytest.approx(want)
        assert float(quantize(y, step)) == pytest.approx(want)
    ys = np.linspace(-60, -40, 2001)
    assert np.abs(quantize(ys, 1.0) - ys).max() <= 0.5 + 1e-12  # the error of rounding: at most half a step


def test_sample_hold_holds_between_samples():
    out = _chain(SampleHoldSystem(T, initial=-7.0))
    for t in np.arange(0.0, 0.3, 0.0037):
        k = math.floor(t / T + 1e-9)
        assert out(0, t) == pytest.approx(_ramp(k * T), abs=1e-12)  # y(t_k) on t_k <= t < t_k+1


@pytest.mark.parametrize("n", [1, 2, 5])
def test_latency_is_exact_to_a_sample(n):
    """SampleHold -> Latency(N): y_out(t) = y(t_k - N T), the initial value before the first N samples."""
    out = _chain(SampleHoldSystem(T, initial=-7.0), LatencySystem(n, T, initial=-7.0))
    for t in np.arange(0.0, 0.3, 0.0037):
        k = math.floor(t / T + 1e-9)
        want = _ramp((k - n) * T) if k >= n else -7.0
        assert out(1, t) == pytest.approx(want, abs=1e-12)


def test_dropout_holds_the_last_value_that_arrived():
    """Per interval the output is the held ramp (the sample arrived) or the last arrival (it was lost), as the
    generator's draws say; the losses are the seed's, the same on a second run."""
    p, seed = 0.3, 7
    out = _chain(SampleHoldSystem(T, initial=-7.0), DropoutSystem(p, T, seed, initial=-7.0))
    s, last, lost = dropout_state(seed), -7.0, 0
    for k in range(300):
        t = k * T + 0.5 * T
        s = dropout_next(s)  # the update at t_k steps the generator; interval k reads s[k + 1]
        if dropout_kept(s, p) == 1.0:
            last = _ramp(k * T)
        else:
            lost += 1
        assert out(1, t) == pytest.approx(last, abs=1e-12)
    assert 0 < lost < 300


@pytest.mark.parametrize("p", [0.1, 0.3])
def test_dropout_frequency_within_standard_errors(p):
    """Over 20000 samples the share lost is p within 4 standard errors sqrt(p (1 - p) / N), for each seed;
    consecutive losses come at p^2 (the draws independent to that order); different seeds, different losses."""
    n = 20000
    seqs = []
    for seed in range(4):
        s, lost = dropout_state(seed), []
        for _ in range(n):
            lost.append(dropout_kept(s, p) == 0.0)
            s = dropout_next(s)
        lost = np.array(lost)
        se = math.sqrt(p * (1 - p) / n)
        assert abs(lost.mean() - p) < 4 * se
        both = (lost[1:] & lost[:-1]).mean()
        assert abs(both - p * p) < 4 * math.sqrt(p * p * (1 - p * p) / n)
        seqs.append(lost)
    assert not np.array_equal(seqs[0], seqs[1])


def test_generator_is_exact_integer_arithmetic():
    """Every state is an integer below M and the draws lie in [0, 1): the Python and the C++ evaluations agree
    bit for bit; the symbolic update is the same function."""
    s = dropout_state(123)
    x = Variable("s")
    e = dropout_next(Expression(x))
    for _ in range(1000):
        nxt = dropout_next(s)
        assert nxt == int(nxt) and 0 <= nxt < LCG_M and 0.0 <= dropout_draw(s) < 1.0
        assert e.Evaluate({x: s}) == nxt
        s = nxt


def test_models_are_scalar_generic():
    for system in (SampleHoldSystem(T, 1.0), Quantizer(1.0), DropoutSystem(0.1, T, 0, 1.0), LatencySystem(3, T, 1.0)):
        assert system.ToAutoDiffXd() is not None and system.ToSymbolic() is not None


def test_sensor_list_from_yaml():
    sc = parse_scenario("source:\n  sensor: [!Quantized {step: 1.0}, !SampleHold {period: 0.01}, "
                        "!Dropout {probability: 0.1, seed: 3}, !Latency {delay: 0.02}]\n")
    assert sc.source.sensor == [Quantized(1.0), SampleHold(0.01), Dropout(0.1, 3), Latency(0.02)]
    assert parse_scenario(sc.to_yaml()).source.sensor == sc.source.sensor  # navesc show round-trips


BAD = {
    "zero step": ("[!SampleHold {period: 0.01}, !Quantized {step: 0}]", "source.sensor[1].step: must be positive"),
    "nan step": ("[!SampleHold {period: 0.01}, !Quantized {step: .nan}]", "source.sensor[1].step: must be positive"),
    "probability 1": ("[!SampleHold {period: 0.01}, !Dropout {probability: 1.0}]",
                      "source.sensor[1].probability: must be from 0 to below 1"),
    "negative seed": ("[!SampleHold {period: 0.01}, !Dropout {seed: -1}]", "source.sensor[1].seed: must be from 0"),
    "zero period": ("[!SampleHold {period: 0}]", "source.sensor[0].period: must be positive"),
    "tiny period": ("[!SampleHold {period: 1.0e-7}]", "source.sensor[0].period: must be at least"),
    "no hold": ("[!Quantized {step: 1.0}]", "source.sensor: needs exactly one !SampleHold"),
    "two holds": ("[!SampleHold {period: 0.01}, !SampleHold {period: 0.02}]", "source.sensor: needs exactly one"),
    "dropout first": ("[!Dropout {}, !SampleHold {period: 0.01}]", "source.sensor[0]: !Dropout acts per sample"),
    "latency first": ("[!Latency {}, !SampleHold {period: 0.01}]", "source.sensor[0]: !Latency acts per sample"),
    "fractional delay": ("[!SampleHold {period: 0.01}, !Latency {delay: 0.015}]",
                         "source.sensor[1].delay: must be a whole number"),
    "unknown model": ("[!Blur {}]", "source.sensor[0]: unknown type !Blur"),
}


@pytest.mark.parametrize("case", BAD)
def test_bad_sensor_values_are_refused_in_one_line(case):
    text, message = BAD[case]
    with pytest.raises(ScenarioError) as err:
        parse_scenario(f"source:\n  sensor: {text}\n", source="bad.yaml")
    assert str(err.value).startswith("bad.yaml: ") and message in str(err.value)
    assert "\n" not in str(err.value)


def test_no_sensor_list_builds_the_same_diagram():
    """Without ``source.sensor`` the Diagram has the systems and the sensor's ports it had before."""
    sc = load_scenario("particle_beacon")
    built = build_diagram(sc, with_loggers=False)
    names = {s.get_name() for s in built.diagram.GetSystems()}
    assert not any(n.startswith(System.SENSOR_MODEL) for n in names)
    sensor = built.diagram.GetSubsystemByName(System.SOURCE_SENSOR)
    assert sensor.num_input_ports() == 1 and sensor.num_output_ports() == 2  # q; f0, grad_f0
    with_chain = dataclasses.replace(sc, source=dataclasses.replace(sc.source, sensor=[SampleHold(T)]))
    names2 = {s.get_name() for s in build_diagram(with_chain, with_loggers=False).diagram.GetSystems()}
    assert names2 - names == {f"{System.SENSOR_MODEL}0_SampleHold"}


def _tight(sc, sensor, **source):
    sc = dataclasses.replace(sc, source=dataclasses.replace(sc.source, sensor=sensor, **source))
    return dataclasses.replace(sc, simulator=SimulatorConfig(
        integration_scheme="runge_kutta5", accuracy=1e-10, max_step_size=0.005, use_error_control=True))


CHAIN = [Quantized(0.1), SampleHold(T), Dropout(0.1, 0), Latency(0.02)]  # 0.1 dB: the stall-free step


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["chain", "chain with noise", "sampled ESC", "in space"])
def test_compiled_and_modular_paths_agree_with_a_sensor_chain(variant):
    sc = load_scenario("particle_beacon")
    if variant == "in space":
        sc = _tight(load_scenario("particle_spheres"), [SampleHold(T), Quantized(0.01), Latency(T)])
    elif variant == "chain":
        sc = _tight(sc, CHAIN)
    elif variant == "chain with noise":
        sc = _tight(sc, CHAIN, noise_std=0.5, noise_period=0.005)
    else:
        sc = _tight(dataclasses.replace(sc, esc=dataclasses.replace(sc.esc, loop=Sampled())), CHAIN)
    fast = simulate(sc, duration=4.0)
    ref = simulate(sc, duration=4.0, implementation="modular")
    assert fast.summary["run"]["implementation"] == "fast" and "fallback" not in fast.summary["run"]
    assert ref.summary["run"]["implementation"] == "modular"
    assert fast.t.shape == ref.t.shape
    assert np.abs(fast.p_hat - ref.p_hat).max() < 1e-6
    assert np.abs(fast.q - ref.q).max() < 1e-6
    assert np.abs(fast.phi - ref.phi).max() < 1e-6
    assert np.linalg.norm(fast.p_hat[-1] - fast.p_hat[0]) > 0.05  # it went somewhere


def test_the_loop_reads_the_held_measurement():
    """In the loop, the f0 that the navigation function reads is g of the y sampled at the last t_k, held until
    t_k+1: constant between samples, the transform of the sensor's y at the sample time."""
    sc = load_scenario("particle_beacon")
    period = 0.05
    sc = dataclasses.replace(sc, source=dataclasses.replace(sc.source, sensor=[SampleHold(period)]))
    built = build_diagram(sc, with_loggers=False)
    sensor = built.diagram.GetSubsystemByName(System.SOURCE_SENSOR)
    sim = Simulator(built.diagram)
    sim.Initialize()

    def read(t, port):
        sim.AdvanceTo(t)
        return float(sensor.GetOutputPort(port).Eval(sensor.GetMyContextFromRoot(sim.get_context()))[0])
    field = sc.make_source_field()
    for k in (1, 2, 5):
        y_k = read(k * period, "y")  # the y that the update at t_k samples
        held = [read(k * period + f * period, "f0") for f in (0.1, 0.5, 0.9)]
        assert held[0] == held[1] == held[2] == pytest.approx(field.f0_of(y_k), rel=1e-12)
    assert read(6.5 * period, "f0") != read(7.5 * period, "f0")


def test_a_chain_beside_an_online_map_runs_modular_and_says_why(capsys):
    sc = load_scenario("particle_unknown")
    sc = dataclasses.replace(sc, source=dataclasses.replace(sc.source, sensor=[SampleHold(T)]))
    assert implementation_for(sc, "fast") == "modular"
    assert "sensor chain (source.sensor) beside an online map" in capsys.readouterr().err
    assert implementation_for(load_scenario("particle_unknown"), "fast") == "fast"
