"""Floquet analysis of the true ESC loop near the source.

The paper's appendix system (the probe placed at p_hat + alpha z; state p_hat, eta) is periodic in t with
period T = 2 pi / omega. Near the source it has a periodic orbit, found by shooting over whole periods:
solve Phi_T(x0) = x0 by Newton's method, where Phi_T is the flow over one period and its Jacobian, the
monodromy matrix M = d Phi_T / d x0, comes from trajectory sensitivities: the loop Diagram converted to
AutoDiffXd and simulated with a fixed-step integrator from x0 seeded with the identity. The Floquet
exponents are log(mu_i) / T for the eigenvalues mu_i of M; averaging theory predicts two close to the
averaged eigenvalues and one close to -h (the high-pass filter).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.autodiffutils import AutoDiffXd, ExtractGradient, ExtractValue, InitializeAutoDiff
from pydrake.systems.analysis import (
    ApplySimulatorConfig,
    InitializeParams,
    Simulator,
    Simulator_,
    SimulatorConfig,
)

from ..wiring.compiled import initial_state
from ..wiring.diagrams import build_probe_loop
from .linearization import source_time_and_position

__all__ = ["FloquetAnalysis", "PeriodMap", "floquet_analysis"]


def _state_names(built) -> list[str]:
    """Name of each continuous state of the probe loop, in the Diagram's order."""
    ctx = built.diagram.CreateDefaultContext()
    names = [""] * ctx.num_continuous_states()
    marker = np.arange(len(names), dtype=float)
    ctx.SetContinuousState(marker)
    for s, labels in ((built.loop.filter, ["eta"]), (built.loop.esc, ["p_hat_x", "p_hat_y"])):
        vals = s.GetMyContextFromRoot(ctx).get_continuous_state_vector().CopyToVector()
        for v, label in zip(vals, labels):
            names[int(v)] = label
    return names


_NO_INIT_EVENTS = InitializeParams(suppress_initialization_events=True)


class PeriodMap:
    """Phi_T: the flow of the probe loop over one dither period from time t0, with a fixed-step integrator.

    ``__call__(x0)`` integrates in float; ``monodromy(x0)`` integrates the AutoDiffXd-converted Diagram
    with x0 seeded with the identity and returns (Phi_T(x0), d Phi_T / d x0).
    """

    def __init__(self, scenario, t0: float = 0.0, steps_per_period: int = 400,
                 scheme: str = "runge_kutta3"):
        self.scenario = scenario
        self.T = 2.0 * np.pi / scenario.esc.omega
        self.t0 = t0
        self.config = SimulatorConfig(
            integration_scheme=scheme, max_step_size=self.T / steps_per_period, use_error_control=False
        )
        self.built = build_probe_loop(scenario)
        self.diagram = self.built.diagram
        self.diagram_ad = self.diagram.ToAutoDiffXd()
        self.state_names = _state_names(self.built)
        self._sim = Simulator(self.diagram)
        ApplySimulatorConfig(self.config, self._sim)
        self._sim_ad = Simulator_[AutoDiffXd](self.diagram_ad)
        ApplySimulatorConfig(self.config, self._sim_ad)

    def initial_guess(self, p_hat) -> np.ndarray:
        """State with p_hat given and eta = y(t0) (the filter's own initialization)."""
        ctx = self.diagram.CreateDefaultContext()
        ctx.SetTime(self.t0)
        self.built.loop.esc.GetMyContextFromRoot(ctx).SetContinuousState(np.asarray(p_hat, dtype=float))
        return initial_state(self.diagram, ctx)

    def __call__(self, x0, periods: int = 1) -> np.ndarray:
        ctx = self._sim.get_mutable_context()
        ctx.SetTime(self.t0)
        ctx.SetContinuousState(np.asarray(x0, dtype=float))
        self._sim.Initialize(_NO_INIT_EVENTS)  # x0 is the state: the filter must not reset eta
        self._sim.AdvanceTo(self.t0 + periods * self.T)
        return ctx.get_continuous_state_vector().CopyToVector()

    def monodromy(self, x0) -> tuple[np.ndarray, np.ndarray]:
        ctx = self._sim_ad.get_mutable_context()
        x_ad = InitializeAutoDiff(np.asarray(x0, dtype=float)).flatten()
        ctx.SetTime(AutoDiffXd(self.t0))
        ctx.SetContinuousState(x_ad)
        self._sim_ad.Initialize(_NO_INIT_EVENTS)
        self._sim_ad.AdvanceTo(self.t0 + self.T)
        xT = ctx.get_continuous_state_vector().CopyToVector()
        return ExtractValue(xT).flatten(), ExtractGradient(xT)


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


def floquet_analysis(scenario, tol: float = 1e-12, max_iter: int = 12,
                     steps_per_period: int = 400) -> FloquetAnalysis:
    """Find the periodic orbit of the true loop near the source by shooting, and its Floquet exponents.

    Args:
        scenario: a Scenario with the continuous loop and a map fixed near the source.
        tol: Newton's stopping tolerance on |Phi_T(x0) - x0|.
        max_iter: Newton iterations at most.
        steps_per_period: fixed RK3 steps per dither period.
    Returns:
        The FloquetAnalysis.
    """
    t0, source = source_time_and_position(scenario)
    T = 2.0 * np.pi / scenario.esc.omega
    t0 = np.ceil(t0 / T) * T  # whole periods: the loop is periodic in t with period T from here on
    pm = PeriodMap(scenario, t0, steps_per_period)
    x = pm.initial_guess(source)
    residuals = []
    for _ in range(max_iter):
        xT, M = pm.monodromy(x)
        r = xT - x
        residuals.append(float(np.linalg.norm(r)))
        if residuals[-1] < tol:
            break
        x = x - np.linalg.solve(M - np.eye(len(x)), r)
    xT, M = pm.monodromy(x)
    mu = np.linalg.eigvals(M)
    exponents = np.log(mu.astype(complex)) / T
    order = np.lexsort((exponents.imag, exponents.real))
    return FloquetAnalysis(T, x, pm.state_names, M, mu[order], exponents[order], residuals)
