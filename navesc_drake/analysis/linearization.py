"""Linearisation of the averaged model at the source.

Drake's ``Linearize`` of the averaged loop (SourceSensor + NavigationFunction [+ LogBarrier] + AveragedModel)
at p_av = p*, beside the closed form A = K [I + (h/omega) J] beta(p*)^(-1/k) diag(2 q_x, 2 q_y). For the
normalized loop the averaged model also holds the filtered mean square s of e (equilibrium s* = 0 at the
source, where the speed normalisation is 1) and reads grad psi = grad phi / (1 - phi + delta): its closed
form is A / (1 + delta) on p_av and -omega_l on s. The sampled ESC averages to the continuous loop's model.
The map is the scenario's known one, or ``obstacle_map`` (e.g. the one an online run ends with).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.framework import DiagramBuilder, InputPortSelection, OutputPortSelection
from pydrake.systems.primitives import Linearize

from ..model.averaging import averaged_jacobian_at_source
from ..model.log_barrier import DELTA as BARRIER_DELTA
from ..wiring.averaged import add_averaged_model

__all__ = ["AveragedLinearization", "linearization_map", "linearize_averaged", "models_used", "source_time_and_position"]


def source_time_and_position(scenario):
    """The time from which the source stands still, and where."""
    field = scenario.make_source_field()
    t = field.arrival_time()
    return t, np.array(field.source_position(t), dtype=float)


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
    builder = DiagramBuilder()
    averaged = add_averaged_model(builder, scenario)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    averaged.navigation.set_obstacle_map(averaged.navigation.GetMyMutableContextFromRoot(context), nav_map)
    t, source = source_time_and_position(scenario)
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
        e.omega, e.alpha, e.C, e.h, scenario.source.q, nav_map.beta(*source), nav_map.k, e.demodulation_phase,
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
    if e.is_normalized:
        averaged = "the normalized loop's averaged model (p_av and the filtered mean square s of e, s* = 0)"
    elif e.is_discrete:
        averaged = (f"the continuous loop's averaged model (the sampled ESC at omega_s = "
                    f"{e.loop.sample_ratio:g} omega averages to it)")
    elif scenario.dimension == 3:
        averaged = "the averaged model p_av' = blockdiag(K [I + (h/omega) J], K_3) grad phi"
    else:
        averaged = "the averaged model p_av' = K [I + (h/omega) J] grad phi"
    floquet = "the probe loop (the probe at p_hat + alpha z)"
    if scenario.is_wheeled:
        floquet = (f"the whole loop with the {scenario.robot.name} (its pose and wheel speeds in the monodromy; "
                   "the speed and wheel limits differentiated on the side the orbit is on)")
    if e.is_discrete:
        floquet += f"; the ESC's {e.loop.sample_ratio:g} discrete updates per dither period differentiated through"
    if scenario.source.noise_std > 0:
        floquet += f"; without the measurement noise (std {scenario.source.noise_std:g}): the noise-free orbit"
    return {"averaged": averaged, "floquet": floquet}
