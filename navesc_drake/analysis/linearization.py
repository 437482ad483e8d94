"""Linearisation of the averaged model at the source.

Drake's ``Linearize`` of the averaged loop (SourceSensor + NavigationFunction + AveragedModel) at p_av = p*,
beside the closed form A = K [I + (h/omega) J] beta(p*)^(-1/k) diag(2 q_x, 2 q_y).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.framework import DiagramBuilder, InputPortSelection, OutputPortSelection
from pydrake.systems.primitives import Linearize

from ..model.averaging import averaged_jacobian_at_source
from ..wiring.averaged import add_averaged_model

__all__ = ["AveragedLinearization", "linearize_averaged", "source_time_and_position"]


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


def linearize_averaged(scenario) -> AveragedLinearization:
    """Linearize the averaged model at the source with Drake, and the closed form beside it.

    Args:
        scenario: a Scenario with k > 0 on its initial map.
    Returns:
        The AveragedLinearization: A and its eigenvalues from Drake and in closed form.
    """
    builder = DiagramBuilder()
    add_averaged_model(builder, scenario)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    t, source = source_time_and_position(scenario)
    context.SetTime(t)
    context.SetContinuousState(source)
    lin = Linearize(
        diagram,
        context,
        input_port_index=InputPortSelection.kNoInput,
        output_port_index=OutputPortSelection.kNoOutput,
    )
    A = np.array(lin.A())
    nav_map = scenario.make_obstacle_map()
    e = scenario.esc
    A_cf = averaged_jacobian_at_source(
        e.omega, e.alpha, e.C, e.h, scenario.source.q, nav_map.beta(*source), nav_map.k, e.demodulation_phase
    )
    order = lambda v: v[np.lexsort((v.imag, v.real))]  # noqa: E731
    return AveragedLinearization(A, order(np.linalg.eigvals(A)), A_cf, order(np.linalg.eigvals(A_cf)), source)
