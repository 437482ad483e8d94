"""The ring a unicycle seeker circles the source on, predicted and measured (the summary's ``ring``).

The turn-rate seeker (``!TurnRate``) converges to a ring rather than a point: its axle's mean circles the
source at rho*^2 = V_bar / (-kappa H) (``model.unicycle_seeking.angular_ring_radius``), for an isotropic
Hessian H of what the loop measures at the source. The measured ring is the axle's distance to the
source over the last ``RING_WINDOW`` of the run: its mean, its spread (max - min) and its standard
deviation. Such a run has reached when it ends on the ring: the axle's distance within ``RING_TOLERANCE``
of the predicted radius at every sample of the window; its time to reach is the time from which that
distance stays so.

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

__all__ = ["RING_TOLERANCE", "RING_WINDOW", "has_ring", "measured_curvature", "predicted_ring", "ring_summary",
           "time_to_reach"]

RING_WINDOW = 0.2  # the last fifth of the run: the measured ring's window
RING_TOLERANCE = 0.1  # on the ring: the axle's distance within 10 % of the predicted radius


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


def time_to_reach(t: np.ndarray, error: np.ndarray, tolerance: float) -> float | None:
    """The first time after which the error stays within ``tolerance`` until the end (None if it does not end there)."""
    outside = np.nonzero(error > tolerance)[0]
    if len(outside) == 0:
        return float(t[0])
    last = outside[-1]
    return None if last == len(t) - 1 else float(t[last + 1])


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
    """The summary's ``ring``: predicted and measured radius of the axle's circle about the source, and
    whether (and from when) the axle stays within ``RING_TOLERANCE`` of the predicted radius."""
    t, source = result.t, result.source
    dist_all = np.hypot(*(result.pose[:, :2] - source).T)  # the axle's distance to the source
    t_from = float(t[0] + (1.0 - RING_WINDOW) * (t[-1] - t[0]))
    dist = dist_all[t >= t_from]
    measured = float(dist.mean())
    try:
        predicted, why = float(predicted_ring(result.scenario)), None
    except ValueError as err:
        predicted, why = None, str(err)
    if predicted is not None and not np.isfinite(predicted):
        predicted, why = None, "the averaged model has no finite ring (it needs C R_eff < 0)"
    off = None if predicted is None else np.abs(dist_all / predicted - 1.0)  # relative distance to the ring
    worst = None if off is None else float(np.max(off[t >= t_from]))
    return {
        "predicted_radius_m": predicted,
        "prediction_note": why,
        "measured_radius_m": measured,
        "spread_m": float(dist.max() - dist.min()),
        "std_m": float(dist.std()),
        "window_s": [t_from, float(t[-1])],
        "radius_error_rel": None if predicted is None else measured / predicted - 1.0,
        "max_off_ring_rel": worst,
        "tolerance_rel": RING_TOLERANCE,
        "on_ring": bool(worst is not None and worst <= RING_TOLERANCE),
        "time_to_ring_s": None if off is None else time_to_reach(t, off, RING_TOLERANCE),
    }
