"""The ESC loop's gains and its variant, ``esc.loop``: ``!Paper {}`` (the paper's continuous loop),
``!Sampled {sample_ratio}`` (the same loop sampled at omega_s = sample_ratio omega, as in the paper's robot
runs), ``!Normalized {speed, speed_filter}`` (the non-stalling loop: a LogBarrier before the filter and a
speed-normalised integrator) or ``!Newton {K, omega_r, gamma0, max_speed, phi_on, phi_off}`` (the Newton-based loop: a
Hessian estimate and a Riccati filter for its inverse, ``model.newton``) or ``!Attenuating {alpha_min, kappa, rate, lpf, scaled}`` (the paper's loop with an amplitude
that the measurement drives down at the source, ``model.attenuation``). ``!ForwardSpeed {omega0, measure}``, ``!NewtonForwardSpeed {omega0, omega_d, d0, measure}`` and
``!TurnRate {speed, amplitude, measure}`` command a unicycle's twist directly (the source seekers of the
unicycle literature, ``model.unicycle_seeking``). A new loop is a spec, its systems, and one ``wiring.loops.register_loop`` call. ``esc.demodulation``: ``!InPhase {}`` (the paper's) or ``!PhaseCompensated {}``, which
demodulates with z(omega t + atan(h/omega)) and so removes the averaged field's skew term."""


import dataclasses
import math
import typing

from .rules import POSITIVE, POSITIVE_NUMBER, POSITIVE_REAL, Rules, at_most, number, real, rule

__all__ = ["Attenuating", "DemodulationSpec", "EscConfig", "ForwardSpeed", "InPhase", "LoopSpec", "Newton", "NewtonForwardSpeed", "Normalized", "Paper", "TurnRate",
           "PhaseCompensated", "Sampled"]


class _Loop(Rules):
    """What the loop specs share (a base, not a variant): ``problems()`` of their ``RULES``, and a
    continuous loop with no speed cap unless they say otherwise."""

    discrete = False  # sampled (discrete updates) rather than continuous
    normalized = False  # has a speed cap ``speed`` and a LogBarrier before the filter


@dataclasses.dataclass
class Paper(_Loop):
    """The paper's continuous loop: HighPassFilter and DemodulatorIntegrator."""

    name = "paper"


@dataclasses.dataclass
class Sampled(_Loop):
    """The paper's loop sampled at omega_s = sample_ratio * omega (zero-order hold on the command)."""

    name = "sampled"
    discrete = True
    sample_ratio: float = 10.0
    RULES = ((("sample_ratio",), POSITIVE),)


@dataclasses.dataclass
class Normalized(_Loop):
    """The non-stalling loop: psi = -log(1 - phi) before the filter, the integrator's speed capped near
    ``speed`` [m/s] by the low-passed (``speed_filter`` [rad/s]) mean square of e."""

    name = "normalized"
    normalized = True
    speed: float = 0.1
    speed_filter: float = 4.0
    RULES = ((("speed", "speed_filter"), POSITIVE),)


NEWTON_BOUNDS = {"K": 1e3, "omega_r": 1e3, "gamma0": 1e6, "max_speed": 1e3}  # our choice


@dataclasses.dataclass
class Newton(_Loop):
    """The Newton-based loop (Ghaffari, Krstic, Nesic 2012): G = M(t) e, H^ = N(t) e,
    Gamma' = omega_r (Gamma - Gamma H^ Gamma), p_hat' = -K Gamma G, each axis perturbed at its own frequency
    (``model.newton``). Near the source the averaged error decays as e' = -K e whatever the Hessian.

    K [1/s]: the averaged convergence rate; omega_r [rad/s]: the Riccati filter's rate; gamma0: Gamma(0) =
    gamma0 I (a prior of the inverse Hessian); max_speed [m/s]: the cap on |p_hat'| (inactive near the
    source); phi_on < phi_off: the measured y where the Riccati filter is fully on (below phi_on) and off
    (above phi_off, Gamma relaxes to gamma0 I: a gradient descent where grad^2 phi is indefinite;
    ``model.newton.newton_gate``)."""

    name = "newton"
    K: float = 0.5
    omega_r: float = 0.5
    gamma0: float = 0.5
    max_speed: float = 0.5
    phi_on: float = 0.1
    phi_off: float = 0.2
    RULES = ((("K", "omega_r", "gamma0", "max_speed", "phi_on", "phi_off"), POSITIVE_NUMBER),)

    def problems(self) -> list[tuple[str, str]]:
        """(field, problem) for what cannot make this loop."""
        out = super().problems()
        if not out and not self.phi_on < self.phi_off:
            out.append(("phi_on", f"must be below phi_off = {self.phi_off:g}, got {self.phi_on:g}"))
        return out + at_most(self, NEWTON_BOUNDS, out)  # beyond them the speed cap's norm overflows or Gamma is stiff

    def period(self, omega: float, n: int = 2) -> float:
        """The common period of the perturbation and the demodulation (``model.newton.newton_period``)."""
        from ..model.newton import newton_period

        return newton_period(omega, n)

    def perturbation_speed(self, omega: float, alpha: float, n: int = 2) -> float:
        """max_t |alpha dS/dt| <= alpha sqrt(sum omega_i^2)."""
        from ..model.newton import newton_frequencies

        return alpha * math.sqrt(sum(w * w for w in newton_frequencies(omega, n)))

    def perturbation_acceleration(self, omega: float, alpha: float, n: int = 2) -> float:
        """max_t |alpha d^2S/dt^2| <= alpha sqrt(sum omega_i^4)."""
        from ..model.newton import newton_frequencies

        return alpha * math.sqrt(sum(w**4 for w in newton_frequencies(omega, n)))


ATTENUATING_BOUNDS = {"kappa": 1e6, "rate": 1e3, "lpf": 1e3}  # our choice: beyond them the loop is stiff


@dataclasses.dataclass
class Attenuating(_Loop):
    """The paper's loop with an amplitude the measurement drives down at the source (``model.attenuation``):
    nu = (alpha / a) e, p_hat' = C z nu, s' = lpf (min(nu^2, s_cap) - s), a' = -rate (a - min(alpha,
    alpha_min + kappa s)), the probe at p_hat + a z; a(0) = alpha (``esc.alpha``, the cap).

    alpha_min [m]: the amplitude's floor, where it settles at the source; kappa [m]: its gain on s, the
    low-passed mean square of nu (0: an exponential decay to alpha_min that reads no measurement, the
    baseline); rate [1/s]: lambda, the amplitude's rate; lpf [rad/s]: omega_l, the low-pass's cut-off;
    scaled: demodulate nu = (alpha / a) e, so that the averaged gain stays the paper's (False: e, the gain
    shrinking with a)."""

    name = "attenuating"
    alpha_min: float = 0.002
    kappa: float = 30.0
    rate: float = 0.5
    lpf: float = 2.0
    scaled: bool = True
    RULES = ((("alpha_min", "rate", "lpf"), POSITIVE_REAL),
             (("kappa",), rule(lambda k: real(k) and k >= 0, "must be a finite number >= 0, got {v!r}")),
             (("scaled",), rule(lambda v: isinstance(v, bool), "must be true or false, got {v!r}")))

    def problems(self) -> list[tuple[str, str]]:
        """(field, problem) for what cannot make this loop."""
        out = super().problems()
        return out + at_most(self, ATTENUATING_BOUNDS, out)

    def _swing(self, alpha: float) -> float:
        """A bound on |a'|: rate (alpha - alpha_min) (a and its target stay in [alpha_min, alpha])."""
        return self.rate * max(alpha - self.alpha_min, 0.0)

    def perturbation_speed(self, omega: float, alpha: float, n: int = 2) -> float:
        """max_t |d(a z)/dt| <= alpha max|z'| + max|a'| max|z|."""
        from ..model.dither import max_dither_norm, max_dither_speed

        return max_dither_speed(omega, alpha, n) + self._swing(alpha) * max_dither_norm(n)

    def perturbation_acceleration(self, omega: float, alpha: float, n: int = 2) -> float:
        """max_t |d^2(a z)/dt^2| <= alpha max|z''| + 2 max|a'| max|z'| + max|a''| max|z|, with
        |a''| <= rate (|a'| + kappa |s'|) <= rate (rate + 2 lpf) (alpha - alpha_min) (s <= s_cap)."""
        from ..model.dither import max_dither_acceleration, max_dither_norm, max_dither_speed

        swing = self._swing(alpha)
        return (max_dither_acceleration(omega, alpha, n) + 2.0 * swing * max_dither_speed(omega, 1.0, n)
                + swing * (self.rate + 2.0 * self.lpf) * max_dither_norm(n))


MEASURES = ("phi", "f0")  # what a unicycle seeker measures: the navigation function (as every loop) or the raw field
MEASURE = rule(lambda v: v in MEASURES, f"must be one of {', '.join(MEASURES)}, got {{v!r}}")


@dataclasses.dataclass
class ForwardSpeed(_Loop):
    """The unicycle seeker with a tuned forward speed and a constant turn rate (Zhang, Arnold, Ghods,
    Siranosian, Krstic 2007): v = C e sin(omega t) + alpha omega cos(omega t), Omega = omega0, e the washed-out
    measurement (``model.unicycle_seeking``). It commands the unicycle's twist itself (robot: !Unicycle).

    omega0 [rad/s]: the turn rate; measure: "phi" (the navigation function of the agent's map) or "f0" (the
    raw source field)."""

    name = "forward_speed"
    commands_twist = True  # the loop's output is the unicycle's (v, Omega), not a probe reference
    omega0: float = 1.0
    measure: str = "phi"
    RULES = ((("omega0",), rule(lambda v: number(v) and v > 0, "must be a positive finite turn rate, got {v!r}")),
             (("measure",), MEASURE))

    def period(self, omega: float, n: int = 2) -> float:
        """The common period of the dither and the turn, 2 pi / omega0 when omega / omega0 is a whole number
        (the loop is then periodic in t and theta together; otherwise the dither's own period)."""
        ratio = omega / self.omega0
        return 2.0 * math.pi / self.omega0 if abs(ratio - round(ratio)) < 1e-9 else 2.0 * math.pi / omega

    def perturbation_speed(self, omega: float, alpha: float, n: int = 2) -> float:
        """The dither's speed amplitude alpha omega."""
        return alpha * omega

    def perturbation_acceleration(self, omega: float, alpha: float, n: int = 2) -> float:
        """alpha omega^2."""
        return alpha * omega * omega


@dataclasses.dataclass
class NewtonForwardSpeed(_Loop):
    """The Newton version of ``ForwardSpeed`` (Todorovski, Krstic 2025): v = C d e sin(omega t) +
    alpha omega cos(omega t), d' = omega_d d (1 - sgn(C) d (8 / alpha^2) e cos 2 omega t), d(0) = d0; d
    averages to 1 / H, so the rate does not depend on the Hessian H (``model.unicycle_seeking``)."""

    name = "newton_forward_speed"
    commands_twist = True
    omega0: float = 1.0
    omega_d: float = 0.3
    d0: float = 1.0
    measure: str = "phi"
    RULES = ((("omega0", "omega_d", "d0"), POSITIVE_NUMBER), (("measure",), MEASURE))

    period = ForwardSpeed.period
    perturbation_speed = ForwardSpeed.perturbation_speed
    perturbation_acceleration = ForwardSpeed.perturbation_acceleration


@dataclasses.dataclass
class TurnRate(_Loop):
    """The unicycle seeker with a constant forward speed and a tuned turn rate (Cochran, Krstic 2009):
    v = speed, Omega = amplitude omega cos(omega t) + C xi sin(omega t), xi the washed-out measurement
    (``model.unicycle_seeking``). It circles the source on a ring. It commands the unicycle's twist itself
    (robot: !Unicycle); ``esc.alpha`` is not read.

    speed [m/s]: the forward speed V; amplitude [rad]: the heading dither's; measure: "phi" or "f0"."""

    name = "turn_rate"
    commands_twist = True
    speed: float = 0.1
    amplitude: float = 0.2
    measure: str = "phi"
    RULES = ((("speed", "amplitude"), POSITIVE_NUMBER), (("measure",), MEASURE))

    def perturbation_speed(self, omega: float, alpha: float, n: int = 2) -> float:
        """The constant forward speed V."""
        return self.speed

    def perturbation_acceleration(self, omega: float, alpha: float, n: int = 2) -> float:
        """V times the dither's turn-rate amplitude a omega."""
        return self.speed * self.amplitude * omega


LoopSpec = typing.Union[Paper, Sampled, Normalized, Newton, Attenuating, ForwardSpeed, NewtonForwardSpeed, TurnRate]


@dataclasses.dataclass
class InPhase:
    """The paper's demodulation: p_hat' = C z(omega t) e, in phase with the dither. The filter's lead
    atan(h/omega) then turns the averaged field by that angle: K [I + (h/omega) J] grad phi."""

    name = "paper"

    def phase(self, omega: float, h: float) -> float:
        """The demodulation phase [rad] for this omega and h."""
        return 0.0


@dataclasses.dataclass
class PhaseCompensated:
    """Demodulation with z(omega t + atan(h/omega)): the filter's lead cancelled, the averaged field is the
    gradient flow itself, K' grad phi with K' = C alpha omega / (2 sqrt(omega^2 + h^2))."""

    name = "phase_compensated"

    def phase(self, omega: float, h: float) -> float:
        """The demodulation phase [rad] for this omega and h."""
        return math.atan2(h, omega)


DemodulationSpec = typing.Union[InPhase, PhaseCompensated]


@dataclasses.dataclass
class EscConfig:
    """Dither frequency omega [rad/s], amplitude alpha [m], gain C (< 0 descends), HPF cut-off h [rad/s]."""

    omega: float = 40.0
    alpha: float = 0.07
    C: float = -10.0
    h: float = 20.0
    loop: LoopSpec = dataclasses.field(default_factory=Paper)
    demodulation: DemodulationSpec = dataclasses.field(default_factory=InPhase)

    @property
    def demodulation_phase(self) -> float:
        """The phase of the demodulation direction z(omega t + phase) [rad]."""
        return self.demodulation.phase(self.omega, self.h)

    def demodulation_phases(self, n: int = 2) -> tuple:
        """The demodulation phase of each dither frequency: the planar pair's at omega, and in space the
        third axis's at omega_3 (``model.dither``)."""
        from ..model.dither import dither_frequencies

        return tuple(self.demodulation.phase(w, self.h) for w in dither_frequencies(self.omega, n)[1:])

    def loop_period(self, n: int = 2) -> float:
        """The period of the loop (its perturbation and demodulation): the dither's (``model.dither``), or
        the loop type's own ``period``."""
        from ..model.dither import loop_period

        own = getattr(self.loop, "period", None)
        return loop_period(self.omega, n) if own is None else own(self.omega, n)

    def max_perturbation_speed(self, n: int = 2) -> float:
        """A bound on the probe's speed about p_hat: the dither's, or the loop type's own."""
        from ..model.dither import max_dither_speed

        own = getattr(self.loop, "perturbation_speed", None)
        return max_dither_speed(self.omega, self.alpha, n) if own is None else own(self.omega, self.alpha, n)

    def max_perturbation_acceleration(self, n: int = 2) -> float:
        """A bound on the probe's acceleration about p_hat: the dither's, or the loop type's own."""
        from ..model.dither import max_dither_acceleration

        own = getattr(self.loop, "perturbation_acceleration", None)
        return max_dither_acceleration(self.omega, self.alpha, n) if own is None else own(self.omega, self.alpha, n)

    @property
    def is_normalized(self) -> bool:
        """The loop caps the centre's speed (the loop type's ``normalized``)."""
        return self.loop.normalized

    @property
    def is_discrete(self) -> bool:
        """The loop is sampled (the loop type's ``discrete``)."""
        return self.loop.discrete

    @property
    def sample_period(self) -> float:
        """T_s = 2 pi / omega_s (0 for a continuous loop)."""
        return 2.0 * math.pi / (self.loop.sample_ratio * self.omega) if self.is_discrete else 0.0
