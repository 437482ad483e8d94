"""HighPassFilter: steady-state response to a sinusoid, and the initialization eta(0) = y(0)."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput, Sine

from navesc_drake.systems import HighPassFilter


def steady_state_response(h, omega):
    builder = DiagramBuilder()
    sine = builder.AddSystem(Sine(amplitude=1.0, frequency=omega, phase=0.0, size=1))
    hpf = builder.AddSystem(HighPassFilter(h))
    builder.Connect(sine.get_output_port(0), hpf.GetInputPort("y"))
    T = 2 * np.pi / omega
    logger = LogVectorOutput(hpf.GetOutputPort("e"), builder, T / 200)
    diagram = builder.Build()
    sim = Simulator(diagram)
    sim.get_mutable_integrator().set_target_accuracy(1e-10)
    t_settle = 30.0 / h  # e^{-30}: the transient is gone
    sim.AdvanceTo(t_settle + 10 * T)
    log = logger.FindLog(sim.get_context())
    t, e = log.sample_times(), log.data()[0]
    keep = t >= t_settle
    t, e = t[keep], e[keep]
    # least-squares fit e = a sin(omega t) + b cos(omega t)
    A = np.column_stack([np.sin(omega * t), np.cos(omega * t)])
    (a, b), *_ = np.linalg.lstsq(A, e, rcond=None)
    return np.hypot(a, b), np.arctan2(b, a)


@pytest.mark.slow
@pytest.mark.parametrize("h, omega", [(20.0, 40.0), (2.5 * np.pi / 2, 2.5 * np.pi), (5.0, 80.0)])
def test_gain_and_phase_at_omega(h, omega):
    gain, phase = steady_state_response(h, omega)
    assert gain == pytest.approx(omega / np.hypot(omega, h), abs=1e-3)
    assert phase == pytest.approx(np.arctan(h / omega), abs=1e-3)


def test_initialized_to_its_input():
    builder = DiagramBuilder()
    src = builder.AddSystem(ConstantVectorSource([0.7]))
    hpf = builder.AddSystem(HighPassFilter(20.0))
    builder.Connect(src.get_output_port(0), hpf.GetInputPort("y"))
    diagram = builder.Build()
    sim = Simulator(diagram)
    sim.Initialize()
    ctx = hpf.GetMyContextFromRoot(sim.get_context())
    assert ctx.get_continuous_state_vector()[0] == 0.7
    assert hpf.GetOutputPort("e").Eval(ctx)[0] == 0.0


def test_rejects_nonpositive_cutoff():
    with pytest.raises(ValueError):
        HighPassFilter(0.0)
