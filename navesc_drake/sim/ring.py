"""The ring a unicycle seeker circles the source on, predicted and measured (the summary's ``ring``).

The turn-rate seeker (``!TurnRate``) converges to a ring rather than a point: its axle's mean circles the
source at rho*^2 = V_bar / (-kappa H) (``model.unicycle_seeking.angular_ring_radius``), for an isotropic
Hessian H of what the loop measures at the source. The measured ring is the axle's distance to the
source over the last ``RING_WINDOW`` of the run: its mean, its spread (max - min) and its standard
deviation. Such a run has reached when it ends on the ring: the measured radius within ``RING_TOLERANCE``
of the predicted one.

A forward-speed seeker with its sensor off the axle also has an averaged ring, k s / omega0
(``ring_radius``), but of the axle's mean over the dither, which with the forward-speed laws' large dither
(a / omega of a metre in the Todorovski-Krstic setting) is not the axle's mean distance: it is not
stated here.
"""

from __future__ import annotations

import numpy as np

from ..config.esc import TurnRate
from ..model.averaging import hessian_at_source
from ..model.unicycle_seeking import angular_ring_radius

__all__ = ["RING_TOLERANCE", "RING_WINDOW", "has_ring", "measured_curvature", "predicted_ring", "ring_summary"]

RING_WINDOW = 0.2  # the last fifth of the run: the measured ring's window
RING_TOLERANCE = 0.1  # on the ring: the measured radius within 10 % of the predicted one


def measured_curvature(scenario) -> float:
    """The isotropic Hessian H of what the loop measures at the (settled) source: f0's 2 q, or phi's.

    Raises:
        ValueError: for an anisotropic Hessian (the averaged models are for an isotropic one).
    """
    field = scenario.make_source_field()
    q = list(field.q)
    if getattr(scenario.esc.loop, "measure", "phi") == "f0":
        hess = np.diag([2.0 * v for v in q])
    else:
        m = scenario.make_obstacle_map()
        source = np.array(field.source_position(field.arrival_time()), dtype=float)
        hess = hessian_at_source(q, m.beta(*source), m.k)
    eig = np.linalg.eigvalsh(hess)
    if not np.isclose(eig[0], eig[-1], rtol=1e-9):
        raise ValueError(f"the averaged model is for an isotropic Hessian; this one has eigenvalues {eig}")
    return float(eig[0])


def has_ring(scenario) -> bool:
    """Whether the scenario's loop converges to a ring about the source (``!TurnRate``)."""
    return isinstance(scenario.esc.loop, TurnRate)


def predicted_ring(scenario) -> float:
    """The averaged model's ring radius about the source [m] (inf where it has none: C R_eff >= 0).

    Raises:
        ValueError: for an anisotropic Hessian at the source.
    """
    e, loop, robot = scenario.esc, scenario.esc.loop, scenario.robot
    return angular_ring_radius(e.C, loop.speed, loop.amplitude, measured_curvature(scenario), e.omega, e.h,
                               robot.sensor_offset, robot.time_constant)


def ring_summary(result) -> dict:
    """The summary's ``ring``: predicted and measured radius of the axle's circle about the source."""
    t, axle, source = result.t, result.pose[:, :2], result.source
    t_from = float(t[0] + (1.0 - RING_WINDOW) * (t[-1] - t[0]))
    keep = t >= t_from
    dist = np.hypot(*(axle[keep] - source[keep]).T)
    measured = float(dist.mean())
    try:
        predicted, why = float(predicted_ring(result.scenario)), None
    except ValueError as err:
        predicted, why = None, str(err)
    if predicted is not None and not np.isfinite(predicted):
        predicted, why = None, "the averaged model has no finite ring (it needs C R_eff < 0)"
    rel = None if predicted is None else (measured - predicted) / predicted
    return {
        "predicted_radius_m": predicted,
        "prediction_note": why,
        "measured_radius_m": measured,
        "spread_m": float(dist.max() - dist.min()),
        "std_m": float(dist.std()),
        "window_s": [t_from, float(t[-1])],
        "radius_error_rel": rel,
        "tolerance_rel": RING_TOLERANCE,
        "on_ring": bool(rel is not None and abs(rel) <= RING_TOLERANCE),
    }
