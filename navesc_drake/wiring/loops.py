"""The ESC loop variants' builders: for each ``config.esc`` loop type, what feeds the high-pass filter and
which filter and integrator systems it uses. A new loop is its spec class and one ``register_loop`` call
(its YAML tag and its builder); an unregistered loop type is an error."""

from __future__ import annotations

import dataclasses
from typing import Callable

from pydrake.systems.framework import DiagramBuilder

from ..config.esc import Attenuating, ForwardSpeed, Newton, NewtonForwardSpeed, Normalized, Paper, Sampled, TurnRate
from ..config.variants import register_variant
from ..systems.esc.attenuating_integrator import AttenuatingIntegrator
from ..systems.esc.demodulator_integrator import DemodulatorIntegrator
from ..systems.esc.discrete_demodulator_integrator import DiscreteDemodulatorIntegrator
from ..systems.esc.discrete_high_pass_filter import DiscreteHighPassFilter
from ..systems.esc.forward_speed_seeker import ForwardSpeedSeeker
from ..systems.esc.high_pass_filter import HighPassFilter
from ..systems.esc.newton_forward_speed_seeker import NewtonForwardSpeedSeeker
from ..systems.esc.newton_integrator import NewtonIntegrator
from ..systems.esc.turn_rate_seeker import TurnRateSeeker
from ..systems.esc.normalized_demodulator_integrator import NormalizedDemodulatorIntegrator
from ..systems.sensing.log_barrier import LogBarrier
from .names import Port, System, registered

__all__ = ["LOOP_BUILDERS", "LoopBuilder", "loop_builder", "register_loop"]


@dataclasses.dataclass(frozen=True)
class LoopBuilder:
    """How one loop variant is built.

    ``systems(esc, start, max_speed)`` returns the (filter, integrator) pair for the EscConfig ``esc``, the
    centre's start and the anti-windup cap (None: no cap); ``uses_barrier``: the filter reads a LogBarrier's
    psi of the measurement instead of the measurement itself; ``speed_from_C``: the centre moves as
    |p_hat'| <= |C| |z| |e| (the paper's integrator; the runner bounds the probe's speed from it);
    ``averaged``: the AveragedModel (the gradient flow K [I + (h/omega) J] grad phi) is this loop's average,
    so it can run beside it; ``why_not_averaged``: what to say when it is not; ``commands_twist``: the
    integrator's ``twist`` output drives a unicycle directly (its inputs ``e`` and ``pose``), with no probe reference and no tracking controller.
    ``systems(esc, start, max_speed, robot)`` for such a loop (the robot's spec: its sensor offset).
    """

    systems: Callable
    uses_barrier: bool = False
    speed_from_C: bool = True
    averaged: bool = True
    why_not_averaged: str = "its average is not the gradient flow of the AveragedModel"
    commands_twist: bool = False


def _paper(esc, start, max_speed):
    return HighPassFilter(esc.h), DemodulatorIntegrator(esc.omega, esc.alpha, esc.C, tuple(start), max_speed,
                                                        phase=esc.demodulation_phase,
                                                        phase3=esc.demodulation_phases(len(start))[-1])


def _sampled(esc, start, max_speed):
    T = esc.sample_period
    return (DiscreteHighPassFilter(esc.h, T),
            DiscreteDemodulatorIntegrator(esc.omega, esc.alpha, esc.C, T, tuple(start), max_speed,
                                          phase=esc.demodulation_phase,
                                          phase3=esc.demodulation_phases(len(start))[-1]))


def _normalized(esc, start, max_speed):
    loop = esc.loop
    speed = loop.speed if max_speed is None else min(loop.speed, max_speed)
    return HighPassFilter(esc.h), NormalizedDemodulatorIntegrator(
        esc.omega, esc.alpha, esc.C, speed, loop.speed_filter, tuple(start), phase=esc.demodulation_phase)


def _newton(esc, start, max_speed):
    loop = esc.loop
    speed = loop.max_speed if max_speed is None else min(loop.max_speed, max_speed)
    return HighPassFilter(esc.h), NewtonIntegrator(esc.omega, esc.alpha, esc.h, loop.K, loop.omega_r, loop.gamma0,
                                                   tuple(start), speed, loop.phi_on, loop.phi_off)


def _attenuating(esc, start, max_speed):
    loop = esc.loop
    return HighPassFilter(esc.h), AttenuatingIntegrator(
        esc.omega, esc.alpha, esc.C, loop.alpha_min, loop.kappa, loop.rate, loop.lpf, loop.scaled, tuple(start),
        max_speed, phase=esc.demodulation_phase, phase3=esc.demodulation_phases(len(start))[-1])


LOOP_BUILDERS: dict[type, LoopBuilder] = {
    Paper: LoopBuilder(_paper),
    Sampled: LoopBuilder(_sampled),
    Normalized: LoopBuilder(_normalized, uses_barrier=True),
    Newton: LoopBuilder(_newton, speed_from_C=False, averaged=False),
    Attenuating: LoopBuilder(_attenuating, speed_from_C=False, averaged=False,
                             why_not_averaged="its average holds the amplitude and the low-passed mean square beside "
                                              "p_av, model.attenuation; navesc linearize reports it"),
}


def _forward_speed(esc, start, max_speed, robot=None):
    s = getattr(robot, "sensor_offset", 0.0)
    return HighPassFilter(esc.h), ForwardSpeedSeeker(esc.omega, esc.alpha, esc.C, esc.loop.omega0, s)


def _newton_forward_speed(esc, start, max_speed, robot=None):
    loop, s = esc.loop, getattr(robot, "sensor_offset", 0.0)
    return HighPassFilter(esc.h), NewtonForwardSpeedSeeker(esc.omega, esc.alpha, esc.C, loop.omega0, loop.omega_d,
                                                           loop.d0, s)


def _turn_rate(esc, start, max_speed, robot=None):
    loop = esc.loop
    return HighPassFilter(esc.h), TurnRateSeeker(esc.omega, loop.amplitude, esc.C, loop.speed)


def register_loop(spec: type, builder: LoopBuilder) -> type:
    """Register the ESC loop ``spec`` (a dataclass with ``name``, ``discrete``, ``normalized`` and
    ``problems()``): its YAML tag ``!{spec.__name__}`` in ``esc.loop`` and its ``builder``. Returns ``spec``."""
    register_variant("loop", spec)
    LOOP_BUILDERS[spec] = builder
    return spec


def loop_builder(loop) -> LoopBuilder:
    """The registered builder of a loop spec; TypeError for an unregistered type."""
    return registered(LOOP_BUILDERS, loop, "builder for ESC loop")


def add_filter_input(builder: DiagramBuilder, loop, nav, prefix: str = "", f0=None):
    """The measurement the high-pass filter reads: the NavigationFunction's ``y`` (phi - offset), for a
    loop that uses the barrier a LogBarrier's psi(phi) - offset, or for a loop that measures ``"f0"`` the
    raw field's port ``f0``. Returns (output port, LogBarrier or None)."""
    if getattr(loop, "measure", "phi") == "f0" and f0 is not None:
        return f0, None
    if not loop_builder(loop).uses_barrier:
        return nav.GetOutputPort(Port.Y), None
    barrier = builder.AddNamedSystem(prefix + System.LOG_BARRIER, LogBarrier())
    builder.Connect(nav.GetOutputPort(Port.PHI), barrier.GetInputPort(Port.PHI))
    builder.Connect(nav.GetOutputPort(Port.OFFSET), barrier.GetInputPort(Port.OFFSET))
    builder.Connect(nav.GetOutputPort(Port.GRAD_PHI), barrier.GetInputPort(Port.GRAD_PHI))
    return barrier.GetOutputPort(Port.PSI), barrier


def add_controller(builder: DiagramBuilder, esc, start, max_speed=None, prefix: str = "", robot=None):
    """HighPassFilter -> DemodulatorIntegrator of the loop variant ``esc.loop``, the filter's ``y`` open.

    Args:
        builder: the DiagramBuilder.
        esc: the EscConfig (gains and loop variant).
        start: p_hat(0).
        max_speed: the anti-windup cap of |p_hat'| [m/s], or None.
        prefix: prepended to the system names.
        robot: the robot's spec (read by a loop that commands the unicycle's twist).
    Returns:
        (filter, integrator), both added and connected e -> e.
    """
    builder_ = loop_builder(esc.loop)
    extra = (robot,) if builder_.commands_twist else ()
    hpf, integrator = builder_.systems(esc, start, max_speed, *extra)
    hpf = builder.AddNamedSystem(prefix + System.HIGH_PASS_FILTER, hpf)
    integrator = builder.AddNamedSystem(prefix + System.DEMODULATOR_INTEGRATOR, integrator)
    builder.Connect(hpf.GetOutputPort(Port.E), integrator.GetInputPort(Port.E))
    return hpf, integrator


register_loop(ForwardSpeed, LoopBuilder(_forward_speed, speed_from_C=False, averaged=False, commands_twist=True))
register_loop(NewtonForwardSpeed, LoopBuilder(_newton_forward_speed, speed_from_C=False, averaged=False,
                                              commands_twist=True))
register_loop(TurnRate, LoopBuilder(_turn_rate, speed_from_C=False, averaged=False, commands_twist=True))
