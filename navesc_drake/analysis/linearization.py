"""Linearisation of the averaged model at the source.

Drake's ``Linearize`` of the averaged loop (SourceSensor + NavigationFunction [+ LogBarrier] + AveragedModel)
at p_av = p*, beside the closed form A = K [I + (h/omega) J] beta(p*)^(-1/k) diag(2 q_x, 2 q_y). For the
normalized loop the averaged model also holds the filtered mean square s of e (equilibrium s* = 0 at the
source, where the speed normalisation is 1) and reads grad psi = grad phi / (1 - phi + delta): its closed
form is A / (1 + delta) on p_av and -omega_l on s. The sampled ESC averages to the continuous loop's model.

The Newton loop (``config.esc.Newton``) averages to (``model.newton``)

    p_av' = -K Gamma_av grad phi(p_av),
    Gamma_av' = sigma(phi) omega_r (Gamma_av - Gamma_av grad^2 phi Gamma_av) + (1 - sigma) omega_r (gamma0 I - Gamma_av)

(the gate sigma = 1 at the source), on the state (p_av, Gamma_av's upper triangle). Its Jacobian at
(p*, grad^2 phi(p*)^-1) is taken by central differences of that field (grad^2 phi itself by central
differences of the closed-form grad phi), beside the closed form: block triangular, -K I on p_av, -omega_r I
on Gamma_av, whatever grad^2 phi.
The attenuating dither (``config.esc.Attenuating``) averages to ``model.attenuation.averaged_attenuating_field``
on (p_av, alpha, s); its Jacobian at (p*, alpha_min, 0) by central differences, beside the closed form
blockdiag(M grad^2 phi(p*), [[-lambda, lambda kappa], [0, -omega_l]]).
The map is the scenario's known one, or ``obstacle_map`` (e.g. the one an online run ends with).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.framework import DiagramBuilder, InputPortSelection, OutputPortSelection
from pydrake.systems.primitives import Linearize

from ..model.attenuation import attenuating_eigenvalues, averaged_attenuating_field
from ..model.averaging import averaged_jacobian_at_source, hessian_at_source
from ..model.log_barrier import DELTA as BARRIER_DELTA
from ..model.navigation import grad_phi_at, phi_at
from ..model.newton import gamma_entries, gamma_matrix, newton_gate, symmetric_size
from ..wiring.averaged import add_averaged_model

__all__ = ["AveragedLinearization", "linearization_map", "linearize_averaged", "models_used", "newton_averaged_field",
           "source_time_and_position"]

HESSIAN_STEP = 1e-4  # our choice: the central differences of grad phi for grad^2 phi [m]
JACOBIAN_STEP = 1e-6  # our choice: the central differences of the averaged Newton field


def _central_jacobian(f, x, step: float) -> np.ndarray:
    """df/dx by central differences: column j is (f(x + step e_j) - f(x - step e_j)) / (2 step)."""
    return np.column_stack([(f(x + step * e) - f(x - step * e)) / (2 * step) for e in np.eye(len(x))])


def _grad_phi(nav_map, field, t: float = 0.0):
    """p -> the closed-form grad phi(p) (float)."""
    return lambda p: np.array(grad_phi_at(nav_map, field, *p, t=t), dtype=float)


def source_time_and_position(scenario):
    """The time from which the source stands still, and where f0 = 0 then: the source, or a plume's peak a
    little downwind of it (``SourceField.goal_position``)."""
    field = scenario.make_source_field()
    t = field.arrival_time()
    return t, np.array(field.goal_position(t), dtype=float)


def _check_stationary(scenario, nav_map, point, t) -> None:
    """Raise ValueError where grad phi does not vanish at ``point``: a shadowed or mis-estimated field has
    its minimum elsewhere (or a plateau f0 = 0), and the averaged model no equilibrium there."""
    g = _grad_phi(nav_map, scenario.make_source_field(), t)(point)
    if not np.linalg.norm(g) < 1e-6:
        raise ValueError(f"grad phi = {np.linalg.norm(g):.3g} at the source (where f0 = 0 for the truth), not 0: "
                         "the agent's f0 has its minimum elsewhere (shadowing, or estimates off the truth), so the "
                         "averaged model has no equilibrium there to linearise at")


@dataclasses.dataclass
class AveragedLinearization:
    """Drake's A beside the closed form, their eigenvalues, and the source it is taken at."""

    A: np.ndarray  # Drake's Linearize
    eigenvalues: np.ndarray
    A_closed_form: np.ndarray
    eigenvalues_closed_form: np.ndarray
    source: np.ndarray

    @property
    def relative_error(self) -> float:
        return float(np.linalg.norm(self.A - self.A_closed_form) / np.linalg.norm(self.A_closed_form))


def newton_averaged_field(scenario, nav_map=None, t: float = 0.0):
    """The averaged Newton loop's vector field x -> x' on x = (p_av, Gamma_av's upper triangle) (see the
    module's docstring), from the closed-form grad phi of the source field and ``nav_map``."""
    nav_map = scenario.make_obstacle_map() if nav_map is None else nav_map
    field, loop, n = scenario.make_source_field(), scenario.esc.loop, scenario.dimension
    grad = _grad_phi(nav_map, field, t)

    def hessian(p):
        H = _central_jacobian(grad, p, HESSIAN_STEP)
        return 0.5 * (H + H.T)

    def f(x):
        p, G = x[:n], np.array(gamma_matrix(list(x[n:]), n), dtype=float)
        sigma = float(newton_gate(float(phi_at(nav_map, field, *p, t=t)) - nav_map.offset, loop.phi_on, loop.phi_off))
        riccati = sigma * loop.omega_r * (G - G @ hessian(p) @ G) + (1 - sigma) * loop.omega_r * (loop.gamma0 * np.eye(n) - G)
        return np.r_[-loop.K * G @ grad(p), gamma_entries(riccati, n)]
    return f


def _linearize_newton(scenario, nav_map) -> AveragedLinearization:
    t, source = source_time_and_position(scenario)
    n, loop = len(source), scenario.esc.loop
    f = newton_averaged_field(scenario, nav_map, t)
    H = hessian_at_source(scenario.make_source_field().q, nav_map.beta(*source), nav_map.k)
    x0 = np.r_[source, gamma_entries(np.linalg.inv(H), n)]
    A = _central_jacobian(f, x0, JACOBIAN_STEP)
    m = symmetric_size(n)
    # the Riccati filter's dependence on p, d Gamma' / d p_k = -omega_r Gamma (d_k grad^2 phi) Gamma at the
    # source, with d_k grad^2 phi from differences of the closed-form gradient (not of the averaged field)
    gamma = np.linalg.inv(H)
    h = HESSIAN_STEP
    grad = _grad_phi(nav_map, scenario.make_source_field(), t)
    hessian = lambda p: _central_jacobian(grad, p, h)  # noqa: E731
    p_star = np.asarray(source, dtype=float)
    coupling = np.column_stack([
        gamma_entries(-loop.omega_r * gamma @ ((hessian(p_star + h * e) - hessian(p_star - h * e)) / (2 * h)) @ gamma, n)
        for e in np.eye(n)])
    A_cf = np.block([[-loop.K * np.eye(n), np.zeros((n, m))], [coupling, -loop.omega_r * np.eye(m)]])
    order = lambda v: v[np.lexsort((v.imag, v.real))]  # noqa: E731
    return AveragedLinearization(A, order(np.linalg.eigvals(A).astype(complex)), A_cf,
                                 order(np.linalg.eigvals(A_cf).astype(complex)), source)


def _linearize_attenuating(scenario, nav_map) -> AveragedLinearization:
    """Central differences of ``model.attenuation.averaged_attenuating_field`` at (p*, alpha_min, 0), beside
    the closed form blockdiag(M grad^2 phi(p*), [[-lambda, lambda kappa], [0, -omega_l]])."""
    t, source = source_time_and_position(scenario)
    n, field = len(source), scenario.make_source_field()
    f = averaged_attenuating_field(scenario.esc, lambda p: grad_phi_at(nav_map, field, *p, t=t), n)
    x0 = np.r_[source, scenario.esc.loop.alpha_min, 0.0]
    A = _central_jacobian(f, x0, JACOBIAN_STEP)
    A_cf, ev_cf = attenuating_eigenvalues(scenario.esc, field.q, nav_map.beta(*source), nav_map.k)
    ev = np.linalg.eigvals(A).astype(complex)
    return AveragedLinearization(A, ev[np.lexsort((ev.imag, ev.real))], A_cf, ev_cf, source)


def linearize_averaged(scenario, obstacle_map=None) -> AveragedLinearization:
    """Linearize the averaged model at the source with Drake, and the closed form beside it.

    Args:
        scenario: a Scenario (with a map at k > 0: its own, or ``obstacle_map``).
        obstacle_map: the ObstacleMap to linearise on (default: the scenario's known map).
    Returns:
        The AveragedLinearization: A and its eigenvalues from Drake and in closed form.
    """
    nav_map = scenario.make_obstacle_map() if obstacle_map is None else obstacle_map
    if not nav_map.k > 0:
        raise ValueError("the map has k = 0 (phi_0 of an empty map): the averaged model is linearised at k > 0")
    if getattr(scenario.esc.loop, "name", None) == "newton":
        return _linearize_newton(scenario, nav_map)
    if getattr(scenario.esc.loop, "name", None) == "attenuating":
        return _linearize_attenuating(scenario, nav_map)
    builder = DiagramBuilder()
    averaged = add_averaged_model(builder, scenario)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    averaged.navigation.set_obstacle_map(averaged.navigation.GetMyMutableContextFromRoot(context), nav_map)
    t, source = source_time_and_position(scenario)
    _check_stationary(scenario, nav_map, source, t)
    context.SetTime(t)
    context.SetContinuousState(np.r_[source, np.zeros(context.num_continuous_states() - len(source))])  # s* = 0
    lin = Linearize(
        diagram,
        context,
        input_port_index=InputPortSelection.kNoInput,
        output_port_index=OutputPortSelection.kNoOutput,
    )
    A = np.array(lin.A())
    e = scenario.esc
    A_cf = averaged_jacobian_at_source(
        e.omega, e.alpha, e.C, e.h, scenario.make_source_field().q, nav_map.beta(*source), nav_map.k, e.demodulation_phase,
        e.demodulation_phases(len(source))[-1])
    if e.is_normalized:  # grad psi = grad phi / (1 - phi + delta) with phi(p*) = 0; s decays at omega_l
        A_cf = np.block([[A_cf / (1.0 + BARRIER_DELTA), np.zeros((2, 1))], [np.zeros((1, 2)), -e.loop.speed_filter]])
    order = lambda v: v[np.lexsort((v.imag, v.real))]  # noqa: E731
    return AveragedLinearization(A, order(np.linalg.eigvals(A)), A_cf, order(np.linalg.eigvals(A_cf)), source)


def linearization_map(scenario):
    """The map to linearise on and what it is: the known map, or for a run whose map grows the map the
    agent holds at the end of the scenario's run (on the default path). Returns (ObstacleMap, dict)."""
    if not scenario.has_online_map:
        m = scenario.make_obstacle_map()
        return m, {"used": "the known map", "k": float(m.k), "obstacles": len(m.obstacles)}
    from ..sim.simulation import simulate

    result = simulate(scenario)
    m = result.map_state.map
    return m, {"used": f"the map held at the end of the {scenario.duration:g} s run", "k": float(m.k),
               "obstacles": len(m.obstacles), "discoveries": len(result.map_state.discovered)}


def models_used(scenario) -> dict:
    """What the averaged linearisation and the Floquet analysis are of, for ``scenario``."""
    e = scenario.esc
    floquet = "the probe loop (the probe at p_hat + alpha z)"
    if getattr(e.loop, "name", None) == "newton":
        floquet = "the Newton loop (the probe at p_hat + alpha S(t), Gamma in the state)"
        averaged = ("the averaged Newton loop p_av' = -K Gamma grad phi, Gamma' = omega_r (Gamma - Gamma grad^2 phi Gamma) "
                    "(its Jacobian by central differences; closed form -K on p_av, -omega_r on Gamma, and -omega_r Gamma (d_k grad^2 phi) Gamma from p into Gamma)")
    elif getattr(e.loop, "name", None) == "attenuating":
        floquet = "the attenuating loop (the probe at p_hat + a z, the amplitude a and the mean square s in the state)"
        averaged = ("the averaged attenuating loop p_av' = M grad phi, alpha' = -lambda (alpha - min(alpha_max, alpha_min + "
                    "kappa s)), s' = omega_l (mean nu^2 - s) (its Jacobian by central differences; closed form "
                    "blockdiag(M grad^2 phi, [[-lambda, lambda kappa], [0, -omega_l]]))")
    elif e.is_normalized:
        averaged = "the normalized loop's averaged model (p_av and the filtered mean square s of e, s* = 0)"
    elif e.is_discrete:
        averaged = (f"the continuous loop's averaged model (the sampled ESC at omega_s = "
                    f"{e.loop.sample_ratio:g} omega averages to it)")
    elif scenario.dimension == 3:
        averaged = "the averaged model p_av' = blockdiag(K [I + (h/omega) J], K_3) grad phi"
    else:
        averaged = "the averaged model p_av' = K [I + (h/omega) J] grad phi"
    if scenario.is_wheeled:
        floquet = (f"the whole loop with the {scenario.robot.name} (its pose and wheel speeds in the monodromy; "
                   "the speed and wheel limits differentiated on the side the orbit is on)")
    if e.is_discrete:
        floquet += f"; the ESC's {e.loop.sample_ratio:g} discrete updates per dither period differentiated through"
    if scenario.source.noise_std > 0:
        floquet += f"; without the measurement noise (std {scenario.source.noise_std:g}): the noise-free orbit"
    if scenario.source.sensor:
        floquet += "; without the sensor chain (source.sensor): the ideal sensor's orbit"
    return {"averaged": averaged, "floquet": floquet}
