"""Floquet analysis of the true ESC loop near the source.

The paper's appendix system (the probe placed at p_hat + alpha z; state p_hat, eta) is periodic in t with
period T = 2 pi / omega. Near the source it has a periodic orbit, found by shooting over whole periods:
solve Phi_T(x0) = x0 by Newton's method, where Phi_T is the flow over one period and its Jacobian, the
monodromy matrix M = d Phi_T / d x0, comes from trajectory sensitivities: the loop Diagram converted to
AutoDiffXd and simulated with a fixed-step integrator from x0 seeded with the identity. The Floquet
exponents are log(mu_i) / T for the eigenvalues mu_i of M; averaging theory predicts two close to the
averaged eigenvalues and one close to -h (the high-pass filter).

The same holds for the normalized loop (one more state, the filtered mean square s of e) and for the
sampled ESC, whose probe loop is discrete: Phi_T is then the composition of the omega_s / omega updates in
one period, differentiated through each update. A wheeled robot is analysed with its plant in the loop
(pose and wheel speeds in M, the speed and wheel limits' kinks differentiated on the side the orbit is on);
with the sampled ESC the Diagram is hybrid, and the period map integrates the plant between the updates.
The map is the scenario's known one or ``obstacle_map``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from pydrake.autodiffutils import AutoDiffXd, ExtractGradient, ExtractValue, InitializeAutoDiff
from pydrake.systems.analysis import (
    ApplySimulatorConfig,
    InitializeParams,
    Simulator,
    Simulator_,
    SimulatorConfig,
)

from ..model.detection import NoDetection
from ..model.averaging import hessian_at_source
from ..model.dither import dither
from ..model.newton import gamma_entries
from ..wiring.diagrams import build_diagram, build_probe_loop
from .linearization import source_time_and_position

__all__ = ["FloquetAnalysis", "PeriodMap", "floquet_analysis"]


_SPACE = ["p_hat_x", "p_hat_y", "p_hat_z"]  # the integrator's state in space


def _sampled_labels(n: int) -> list[str]:
    """The sampled integrator's state: p_hat, and for the plant its last command v, reference r and
    sample time (3 n + 1)."""
    axes = "xyz"[:n]
    return [f"{name}_{a}" for name in ("p_hat", "v", "r") for a in axes] + ["t_n"]


_LABELS = {1: ["eta"], 2: ["p_hat_x", "p_hat_y"], 3: ["p_hat_x", "p_hat_y", "s"]}
# the loop's own state (the plant's too, where it is in the Diagram); the sampled integrator's memory is not
CORE = ("eta", "p_hat_x", "p_hat_y", "p_hat_z", "s", "x", "y", "theta") + tuple(f"w_{i}" for i in range(8)) + tuple(
    f"gamma_{a}{b}" for a, b in ("xx", "xy", "xz", "yy", "yz", "zz")) + ("alpha",)  # Newton's Gamma, the amplitude


def _state_values(context):
    """The context's state as one vector: the continuous state, then every discrete group in order."""
    parts = [context.get_continuous_state_vector().CopyToVector()]
    parts += [context.get_discrete_state(i).CopyToVector() for i in range(context.num_discrete_state_groups())]
    return np.concatenate(parts)


def _set_state(context, x) -> None:
    i = context.num_continuous_states()
    if i:
        context.SetContinuousState(x[:i])
    for g in range(context.num_discrete_state_groups()):
        n = context.get_discrete_state(g).size()
        context.SetDiscreteState(g, x[i : i + n])
        i += n


def _initialized(diagram, context) -> np.ndarray:
    """The state after the diagram's initialization events (eta = y(t0)), as one vector."""
    context = context.Clone()
    Simulator(diagram, context).Initialize()
    return _state_values(context)


def _state_names(built, dimension: int = 2) -> list[str]:
    """Name of each state of the probe loop, in the Diagram's order."""
    ctx = built.diagram.CreateDefaultContext()
    n = len(_state_values(ctx))
    names = [""] * n
    _set_state(ctx, np.arange(n, dtype=float))
    sampled = len(_state_values(built.loop.esc.GetMyContextFromRoot(ctx))) == 3 * dimension + 1
    systems = [(built.loop.filter, None),
               (built.loop.esc, _sampled_labels(dimension) if sampled else _SPACE if dimension == 3 else None)]
    if built.loop.plant is not None and built.loop.plant.pose is not None:
        n_wheels = built.loop.plant.wheel_speeds.size()
        systems.append((built.loop.plant.plant, ["x", "y", "theta"] + [f"w_{i}" for i in range(n_wheels)]))
    for s, labels in systems:
        vals = _state_values(s.GetMyContextFromRoot(ctx))
        labels = getattr(s, "state_labels", None) or labels or _LABELS.get(len(vals), [f"{s.get_name()}_{i}" for i in range(len(vals))])
        for v, label in zip(vals, labels):
            names[int(v)] = label
    return names


_NO_INIT_EVENTS = InitializeParams(suppress_initialization_events=True)


class _Flow:
    """A Diagram's flow from t0 to t_end (default 0 and T) with a fixed-step integrator (steps of at most
    T / steps_per_period), in float and in the AutoDiffXd-converted Diagram; the state given is the state
    (no initialization events: the filter must not reset eta). ``monodromy`` is on the states ``core``,
    ``full`` makes the whole state of them."""

    t0, core = 0.0, slice(None)

    def __init__(self, diagram, T: float, steps_per_period: int, scheme: str = "runge_kutta3"):
        self.T, self.t_end = T, T
        self.config = SimulatorConfig(
            integration_scheme=scheme, max_step_size=T / steps_per_period, use_error_control=False
        )
        self.diagram, self.diagram_ad = diagram, diagram.ToAutoDiffXd()
        self._sim, self._sim_ad = Simulator(diagram), Simulator_[AutoDiffXd](self.diagram_ad)
        for sim in (self._sim, self._sim_ad):
            ApplySimulatorConfig(self.config, sim)

    def _advance(self, x0, t0: float, t_end: float, ad: bool = False) -> np.ndarray:
        """The whole state at t_end from the whole state x0 at t0."""
        sim = self._sim_ad if ad else self._sim
        ctx = sim.get_mutable_context()
        ctx.SetTime(AutoDiffXd(t0) if ad else t0)
        _set_state(ctx, x0)
        sim.Initialize(_NO_INIT_EVENTS)
        sim.AdvanceTo(t_end)
        return _state_values(ctx)

    def full(self, core) -> np.ndarray:
        return core

    def monodromy(self, x0) -> tuple[np.ndarray, np.ndarray]:
        """(Phi_T(x0), d Phi_T / d x0) on the states ``core``: x0 seeded with the identity."""
        x_ad = InitializeAutoDiff(np.asarray(x0, dtype=float)).flatten()
        xT = self._advance(self.full(x_ad), self.t0, self.t_end, ad=True)[self.core]
        return ExtractValue(xT).flatten(), ExtractGradient(xT)


class PeriodMap(_Flow):
    """Phi_T: the flow of the probe loop over one dither period from time t0, with a fixed-step integrator.

    ``__call__(x0)`` integrates in float; ``monodromy(x0)`` integrates the AutoDiffXd-converted Diagram
    with x0 seeded with the identity and returns (Phi_T(x0), d Phi_T / d x0).
    """

    def __init__(self, scenario, t0: float = 0.0, steps_per_period: int = 400,
                 scheme: str = "runge_kutta3", obstacle_map=None):
        self.scenario = scenario
        self.T = scenario.esc.loop_period(scenario.dimension)
        self.t0 = t0
        fixed = dataclasses.replace(scenario, detection=NoDetection()) if scenario.has_online_map else scenario
        if scenario.source.noise_std > 0:  # a periodic orbit is the noise-free loop's: the noise is left out
            fixed = dataclasses.replace(fixed, source=dataclasses.replace(fixed.source, noise_std=0.0))
        if scenario.source.sensor:  # and the ideal sensor's: a hold, rounding, losses or a delay are left out
            fixed = dataclasses.replace(fixed, source=dataclasses.replace(fixed.source, sensor=[]))
        # a wheeled robot: the whole loop, plant included (with the sampled ESC a hybrid Diagram)
        self.with_plant = scenario.is_wheeled
        self.built = build_diagram(fixed, with_loggers=False) if self.with_plant else build_probe_loop(fixed)
        super().__init__(self.built.diagram, self.T, steps_per_period, scheme)
        self.state_names = _state_names(self.built, scenario.dimension)
        self.obstacle_map = obstacle_map
        # the sampled ESC: start and end on the update times as Drake places them (k T_s), so that a period
        # holds exactly the updates at t0, t0 + T_s, ..., t0 + T - T_s (the one at the end is still pending)
        self._updates = None  # (k0, updates per period) for the sampled ESC
        if scenario.esc.is_discrete:
            Ts = scenario.esc.sample_period
            self._updates = (int(round(t0 / Ts)), int(round(self.T / Ts)))
            self.t0 = self._updates[0] * Ts
        self.t_end = self.end(1)
        if obstacle_map is not None:
            name = self.built.loop.navigation.get_name()
            for diagram, sim in ((self.diagram, self._sim), (self.diagram_ad, self._sim_ad)):
                nav = diagram.GetSubsystemByName(name)
                nav.set_obstacle_map(nav.GetMyMutableContextFromRoot(sim.get_mutable_context()), obstacle_map)

        self.core = [i for i, name in enumerate(self.state_names) if name in CORE]

    def end(self, periods: int) -> float:
        """The time ``periods`` dither periods after t0 (for the sampled ESC the update time k T_s itself)."""
        if self._updates is None:
            return self.t0 + periods * self.T
        k0, per = self._updates
        return (k0 + periods * per) * self.scenario.esc.sample_period

    def initial_guess(self, p_hat) -> np.ndarray:
        """The loop's own state (``CORE``) with p_hat given (s = 0 for the normalized loop) and
        eta = y(t0) (the filter's own initialization)."""
        ctx = self.diagram.CreateDefaultContext()
        if self.obstacle_map is not None:
            nav = self.built.loop.navigation
            nav.set_obstacle_map(nav.GetMyMutableContextFromRoot(ctx), self.obstacle_map)
        ctx.SetTime(self.t0)
        esc = self.built.loop.esc.GetMyMutableContextFromRoot(ctx)
        n = len(_state_values(esc))
        _set_state(esc, self._esc_state(np.asarray(p_hat, dtype=float), n))
        if self.with_plant:  # the robot on its probe reference, at its heading, wheels at rest
            plant = self.built.loop.plant.plant.GetMyMutableContextFromRoot(ctx)
            x = plant.get_continuous_state_vector().CopyToVector()
            e = self.scenario.esc
            x[:2] = np.asarray(p_hat, dtype=float) + e.alpha * np.array(dither(e.omega, self.t0))
            x[3:] = 0.0
            plant.SetContinuousState(x)
        return _initialized(self.diagram, ctx)[self.core]

    def _esc_state(self, p_hat, n: int):
        """The integrator's state for p_hat. The sampled integrator also holds what it planned at the
        sample before t0 (its reference there r, its held command v, that sample's time): made
        consistent with p_hat, so that the probe is at p_hat + alpha z(omega t0) at t0."""
        labels = getattr(self.built.loop.esc, "state_labels", None)
        at_source = getattr(self.built.loop.esc, "state_at_source", None)
        if at_source is not None:  # the attenuating dither: (alpha, s) = (alpha_min, 0) at the source
            tail = at_source()
        elif labels is not None and len(labels) > len(p_hat):  # the Newton loop: Gamma = H^-1 at the source
            m = self.obstacle_map or self.scenario.make_obstacle_map()
            source = source_time_and_position(self.scenario)[1]
            H = hessian_at_source(self.scenario.make_source_field().q, m.beta(*source), m.k)
            tail = gamma_entries(np.linalg.inv(H), len(p_hat))
        elif n == 3 * len(p_hat) + 1:  # the sampled integrator's memory
            e = self.scenario.esc
            Ts, a = e.sample_period, e.alpha
            z0 = np.array(dither(e.omega, self.t0 - Ts, n=len(p_hat)))
            z1 = np.array(dither(e.omega, self.t0, n=len(p_hat)))
            r = p_hat + a * z0
            v = a * (z1 - z0) / Ts
            return np.r_[p_hat, v, r, self.t0 - Ts]
        else:
            tail = np.zeros(n - len(p_hat))
        return np.r_[p_hat, tail] if isinstance(p_hat[0], float) else np.r_[p_hat, [AutoDiffXd(v) for v in tail]]

    def full(self, core) -> np.ndarray:
        """The Diagram's whole state from the loop's own (float or AutoDiffXd)."""
        n = len(self.state_names)
        out = np.empty(n, dtype=object if not isinstance(core[0], float) else float)
        out[self.core] = core
        if n > len(self.core):
            names, dim = self.state_names, self.scenario.dimension
            p_hat = np.array([core[self.core.index(names.index(f"p_hat_{a}"))] for a in "xyz"[:dim]])
            esc = [names.index(label) for label in _sampled_labels(dim)]  # the sampled integrator's, in its order
            out[esc] = self._esc_state(p_hat, len(esc))
        if out.dtype == object:
            out = np.array([v if isinstance(v, AutoDiffXd) else AutoDiffXd(float(v)) for v in out], dtype=object)
        return out

    def __call__(self, x0, periods: int = 1) -> np.ndarray:
        full = self.full(np.asarray(x0, dtype=float)).astype(float)
        return self._advance(full, self.t0, self.end(periods))[self.core]


@dataclasses.dataclass
class FloquetAnalysis:
    """The orbit's initial state, its monodromy matrix, multipliers and exponents log(mu) / T."""

    period: float
    orbit_initial_state: np.ndarray
    state_names: list
    monodromy: np.ndarray
    multipliers: np.ndarray
    exponents: np.ndarray
    newton_residuals: list

    @classmethod
    def of(cls, T: float, x, names, M, residuals, descending: bool = False, turned_back=None):
        """The analysis of the orbit from x with monodromy M: the multipliers are the eigenvalues of M (of
        ``turned_back``, the turn back times M, for a relative orbit), ordered by the exponents log(mu) / T
        (-inf where mu underflows to 0): by real part, then imaginary part, or by real part descending."""
        mu = np.linalg.eigvals(M if turned_back is None else turned_back)
        with np.errstate(divide="ignore", invalid="ignore"):
            exponents = np.log(mu.astype(complex)) / T
        order = np.argsort(-exponents.real) if descending else np.lexsort((exponents.imag, exponents.real))
        return cls(T, x, names, M, mu[order], exponents[order], residuals)


def floquet_analysis(scenario, tol: float = 1e-12, max_iter: int = 12,
                     steps_per_period: int = 400, obstacle_map=None) -> FloquetAnalysis:
    """Find the periodic orbit of the true loop near the source by shooting, and its Floquet exponents.

    Args:
        scenario: a Scenario (its map fixed near the source: its own, or ``obstacle_map``).
        tol: Newton's stopping tolerance on |Phi_T(x0) - x0|.
        max_iter: Newton iterations at most.
        steps_per_period: fixed RK3 steps per dither period (continuous loops).
        obstacle_map: the ObstacleMap to analyse on (default: the scenario's known map).
    Returns:
        The FloquetAnalysis.
    """
    t0, source = source_time_and_position(scenario)
    T = scenario.esc.loop_period(scenario.dimension)
    t0 = np.ceil(t0 / T) * T  # whole periods: the loop is periodic in t with period T from here on
    pm = PeriodMap(scenario, t0, steps_per_period, obstacle_map=obstacle_map)
    x = pm.initial_guess(source)
    names = [pm.state_names[i] for i in pm.core]
    angles = [i for i, name in enumerate(names) if name == "theta"]  # a heading: periodic modulo 2 pi (a
    # differential drive that follows the dither's circle turns once a period)
    residuals = []
    for _ in range(max_iter):
        xT, M = pm.monodromy(x)
        r = xT - x
        r[angles] = (r[angles] + math.pi) % (2.0 * math.pi) - math.pi
        residuals.append(float(np.linalg.norm(r)))
        if residuals[-1] < tol:
            break
        x = x - np.linalg.solve(M - np.eye(len(x)), r)
    xT, M = pm.monodromy(x)
    return FloquetAnalysis.of(T, x, names, M, residuals)
