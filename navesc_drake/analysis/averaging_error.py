"""How far the true loop is from its averaged model, and how close it gets to the source.

* ``deviation_scaling``: sup_{t in window} |p_hat - p_av| against epsilon = alpha |C| / omega for a sweep of
  omega and of alpha (the O(epsilon) law of the paper's proof, Eq. avg_dynamics); the log-log slope is ~1.
  Averaging bounds |p_hat - p_av| by O(epsilon) on a fixed interval of the averaged model's own time,
  s = alpha |C| t (its gain K is proportional to alpha |C|), so each sweep keeps the averaged path the
  same and changes epsilon alone. In the omega sweep h/omega is held at the scenario's ratio (our
  choice): K [I + (h/omega) J] is unchanged, and so is the window. In the alpha sweep the window is
  ``window`` at the scenario's alpha and scales as alpha_0 / alpha: a fixed window would compare
  averaged paths of different lengths, and where the longer one passes an obstacle (in space,
  particle_spheres at alpha = 0.14 covers twice the path of alpha = 0.07 in 10 s) the constant of the law
  changes with alpha, not epsilon.
* ``residual_neighbourhood``: the ESC centre's periodic orbit near the source (Floquet shooting) against
  alpha^2 + 1/omega^2 (the neighbourhood of [Zhang 2007, Thm. 1]). Beside it, the prediction of
  second-order averaging: the centre sits where the demodulated gradient vanishes,
  (1/2 pi) int z(tau) phi(p + alpha z(tau)) d tau = 0, i.e. grad phi + (alpha^2 / 8) grad(Laplacian phi) = 0,
  an O(alpha^2) offset (the dither-averaged phi has its minimum twice as far, at alpha^2 / 4).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..model.navigation import phi_at
from ..sim.simulation import simulate_side_by_side
from .floquet import floquet_analysis
from .linearization import _central_jacobian

__all__ = ["demodulation_equilibrium", "deviation_scaling", "fit_loglog_slope", "residual_neighbourhood"]


def fit_loglog_slope(x, y) -> float:
    """Least-squares slope of log y against log x."""
    return float(np.polyfit(np.log(np.asarray(x, float)), np.log(np.asarray(y, float)), 1)[0])


def _with_esc(scenario, **changes):
    return dataclasses.replace(scenario, esc=dataclasses.replace(scenario.esc, **changes))


def deviation_scaling(
    scenario,
    omegas=(40.0, 80.0, 160.0, 320.0),
    alphas=(0.0175, 0.035, 0.07, 0.14),
    window: float = 10.0,
) -> dict:
    """sup |p_hat - p_av| over [0, T] against epsilon, sweeping omega (h/omega fixed, T = ``window``) and
    alpha (T = ``window`` alpha_0 / alpha, the same interval of the averaged time; alpha_0 the scenario's).

    Returns:
        {"window_s", "h_over_omega", "omega_sweep", "alpha_sweep"}; each sweep {"rows", "slope"}, a row
        {omega or alpha, "epsilon", "window_s", "sup_deviation_m"}.
    """
    ratio = scenario.esc.h / scenario.esc.omega
    alpha0 = scenario.esc.alpha
    out = {"window_s": window, "h_over_omega": ratio}
    for name, values, make, span in (
        ("omega", omegas, lambda v: _with_esc(scenario, omega=float(v), h=ratio * float(v)), lambda v: window),
        ("alpha", alphas, lambda v: _with_esc(scenario, alpha=float(v)), lambda v: window * alpha0 / float(v)),
    ):
        rows = []
        for v in values:
            sc = make(v)
            r = simulate_side_by_side(sc, duration=span(v))
            rows.append({name: float(v), "epsilon": sc.epsilon, "window_s": span(v),
                         "sup_deviation_m": float(r.deviation.max())})
        eps = [row["epsilon"] for row in rows]
        dev = [row["sup_deviation_m"] for row in rows]
        out[f"{name}_sweep"] = {"rows": rows, "slope": fit_loglog_slope(eps, dev)}
    return out


def demodulation_equilibrium(scenario, n: int = 256, iterations: int = 20) -> np.ndarray:
    """The point p where (1/2 pi) int z(tau) phi(p + alpha z(tau)) d tau = 0 (trapezoid rule, Newton with a
    finite-difference Jacobian), for the source at rest."""
    m, f = scenario.make_obstacle_map(), scenario.make_source_field()
    t = f.arrival_time()
    a = scenario.esc.alpha
    tau = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    zx, zy = np.sin(tau), -np.cos(tau)

    def g(p):
        v = phi_at(m, f, p[0] + a * zx, p[1] + a * zy, t=t)
        return np.array([np.mean(zx * v), np.mean(zy * v)])

    p = np.array(f.source_position(t), dtype=float)
    d = 1e-6
    for _ in range(iterations):
        r = g(p)
        step = np.linalg.solve(_central_jacobian(g, p, d), r)
        p = p - step
        if np.linalg.norm(step) < 1e-15:
            break
    return p


def residual_neighbourhood(
    scenario,
    points=((40.0, 0.035), (40.0, 0.07), (40.0, 0.14), (80.0, 0.07), (160.0, 0.07)),
) -> dict:
    """The periodic orbit's ESC centre near the source, for (omega, alpha) pairs (h/omega fixed)."""
    ratio = scenario.esc.h / scenario.esc.omega
    rows = []
    for omega, alpha in points:
        sc = _with_esc(scenario, omega=float(omega), alpha=float(alpha), h=ratio * float(omega))
        fa = floquet_analysis(sc)
        names = fa.state_names
        p_orbit = np.array([fa.orbit_initial_state[names.index("p_hat_x")], fa.orbit_initial_state[names.index("p_hat_y")]])
        source = np.array(sc.make_source_field().final_position)
        p_pred = demodulation_equilibrium(sc)
        rows.append(
            {
                "omega": float(omega),
                "alpha": float(alpha),
                "alpha2_plus_inv_omega2": alpha**2 + 1.0 / omega**2,
                "residual_m": float(np.hypot(*(p_orbit - source))),
                "predicted_residual_m": float(np.hypot(*(p_pred - source))),
                "orbit_centre": p_orbit.tolist(),
                "predicted_centre": p_pred.tolist(),
            }
        )
    return {"rows": rows}
