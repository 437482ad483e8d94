"""Work-precision benchmark: the project's Drake paths against the same equations in scipy.integrate.

What a user would write by hand is the paper's appendix system (Eq. es_ode2) in (p_hat, eta) with phi
coded directly; ``scipy_problem`` is exactly that (plain Python floats, no package code). Every method
integrates particle_static over the same span from the same initial state; the error is the distance of the
final ESC centre p_hat(T) to a tight reference (scipy DOP853 at rtol 1e-11). Times are integration wall
times, the best of ``repeats`` runs in this process; the one-off cost of building and compiling a Diagram
is reported separately ("setup"). The fast path is timed as its compiled Diagram (``build_compiled_loop``:
the measurement group and the controller group) under Drake's Simulator and nothing else, the final p_hat
read from the Context (scipy, likewise, returns only its steps; Drake's loggers cost about 20 % even when
they never fire).

The headline is the ratio of scipy's best time to the project's best time at equal error: for each method,
the shortest time among its runs whose error is <= 1e-4 m.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder

from ..config.esc import Sampled
from ..config.loading import load_scenario
from ..config.obstacles import Disc
from ..config.validation import validate
from ..sim.event_run import log_times
from ..wiring.compiled_loop import build_compiled_loop
from ..wiring.esc_loop import add_esc_loop
from ..wiring.names import Port, System

__all__ = ["TARGET_ERROR", "TIGHT_ERROR", "logged_comparison", "reference_final", "run_benchmark", "scenario_rates",
           "scipy_problem"]

TARGET_ERROR = 1e-4
TIGHT_ERROR = 1e-6


# -- the same equations, by hand --------------------------------------------------------------------------


def scipy_problem(scenario):
    """(rhs, y0) of the appendix system, written the way a user would: plain Python floats."""
    e = scenario.esc
    om, al, C, h = e.omega, e.alpha, e.C, e.h
    qx_, qy_ = scenario.source.q
    sx, sy = scenario.source.position
    cx0, cy0 = scenario.world.workspace.center
    R2 = scenario.world.workspace.radius ** 2
    obs = [(o.center[0], o.center[1], o.radius**2) for o in scenario.world.obstacles if o.known]
    k = scenario.navigation.k

    def phi(x, y):
        f0 = qx_ * (x - sx) ** 2 + qy_ * (y - sy) ** 2
        b = R2 - (x - cx0) ** 2 - (y - cy0) ** 2
        for cx, cy, r2 in obs:
            b *= (x - cx) ** 2 + (y - cy) ** 2 - r2
        return f0 / (f0**k + b) ** (1.0 / k)

    def rhs(t, s):
        px, py, eta = s
        sn, cs = math.sin(om * t), math.cos(om * t)
        err = phi(px + al * sn, py - al * cs) - eta
        return [C * sn * err, -C * cs * err, h * err]

    x0, y0 = scenario.start
    return rhs, [x0, y0, phi(x0, y0 - al)]


def reference_final(scenario, duration: float) -> np.ndarray:
    """The final p_hat of a tight reference solve (scipy DOP853 at rtol 1e-11) of the same equations."""
    from scipy.integrate import solve_ivp

    rhs, y0 = scipy_problem(scenario)
    sol = solve_ivp(rhs, (0.0, duration), y0, method="DOP853", rtol=1e-11, atol=1e-13)
    return sol.y[:2, -1]


def _best_of(repeats: int, run):
    """(the shortest wall time of ``repeats`` calls of ``run()``, the last call's result)."""
    best, out = math.inf, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = run()
        best = min(best, time.perf_counter() - t0)
    return best, out


def run_scipy(scenario, duration: float, method: str, rtol: float, repeats: int, t_eval=None) -> dict:
    """One scipy method at one rtol: the best wall time of ``repeats`` solves, its evaluations, final p_hat
    and samples (the solution returned at ``t_eval``, if given, else at its steps)."""
    from scipy.integrate import solve_ivp

    rhs, y0 = scipy_problem(scenario)
    best, sol = _best_of(repeats, lambda: solve_ivp(rhs, (0.0, duration), y0, method=method, rtol=rtol,
                                                    atol=rtol * 1e-3, t_eval=t_eval))
    return {"wall_s": best, "setup_s": 0.0, "evaluations": int(sol.nfev), "p_hat": sol.y[:2, -1],
            "samples": int(len(sol.t))}


# -- the project's paths -----------------------------------------------------------------------------------


def _config(scheme: str, accuracy: float | None, step: float) -> SimulatorConfig:
    if accuracy is None:  # fixed step
        return SimulatorConfig(integration_scheme=scheme, max_step_size=step, use_error_control=False)
    return SimulatorConfig(integration_scheme=scheme, accuracy=accuracy, max_step_size=step, use_error_control=True)


def _build(scenario, implementation: str):
    """(diagram, context, read p_hat from a context) with no per-step logging."""
    quiet = dataclasses.replace(scenario, log_period=1e6)
    if implementation == "fast":
        loop = build_compiled_loop(quiet)
        return loop.diagram, loop.context, lambda c: loop.state_of(System.DEMODULATOR_INTEGRATOR, c)[:2]  # p_hat
    builder = DiagramBuilder()
    esc = add_esc_loop(builder, quiet).esc
    loop = builder.Build()
    context = loop.CreateDefaultContext()
    return loop, context, lambda c: esc.GetOutputPort(Port.P_HAT).Eval(esc.GetMyContextFromRoot(c))


def run_drake(scenario, duration: float, implementation: str, config: SimulatorConfig,
              repeats: int) -> dict:
    """One project path and SimulatorConfig: the best integration time of ``repeats``, the setup time, the
    derivative evaluations and the final p_hat."""
    best, evals, p_hat, setup = math.inf, 0, None, math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        diagram, context, read = _build(scenario, implementation)
        simulator = Simulator(diagram, context)
        ApplySimulatorConfig(config, simulator)
        simulator.Initialize()
        t1 = time.perf_counter()
        simulator.AdvanceTo(duration)
        t2 = time.perf_counter()
        setup, best = min(setup, t1 - t0), min(best, t2 - t1)
        evals = int(simulator.get_integrator().get_num_derivative_evaluations())
        p_hat = np.array(read(simulator.get_context()), dtype=float)
    return {"wall_s": best, "setup_s": setup, "evaluations": evals, "p_hat": p_hat}


# -- the plan ----------------------------------------------------------------------------------------------


def plan(quick: bool, omega: float):
    """(family, label, runner) triples: which methods at which tolerances. The grids are about equally
    dense on both sides near the 1e-4 m target (steps of about 1.5x in tolerance, 5 % in step size), so
    that neither side's time at the target depends on where its grid happens to fall."""
    T = 2 * math.pi / omega
    rk5 = (3e-6, 1e-6, 3e-7) if quick else (1e-5, 3e-6, 1e-6, 3e-7, 1e-7)
    fixed = (5.25, 6) if quick else (5, 5.25, 5.5, 6, 7, 8)
    rows = []
    for acc in rk5:
        rows.append(("drake fast RK5", f"accuracy {acc:g}", ("fast", _config("runge_kutta5", acc, 0.05))))
    for n in fixed:
        rows.append(("drake fast RK5 fixed", f"step T/{n:g}", ("fast", _config("runge_kutta5", None, T / n))))
    for acc in (1e-6,) if quick else (3e-6, 1e-6, 3e-7):
        rows.append(("drake fast RK3", f"accuracy {acc:g}", ("fast", _config("runge_kutta3", acc, 0.05))))
    for acc in () if quick else (1e-7,):
        rows.append(("drake modular RK5", f"accuracy {acc:g}, max step 0.02", ("modular", _config("runge_kutta5", acc, 0.02))))
    scipy_rtols = {
        "RK45": (1e-6,) if quick else (1e-5, 5e-6, 3e-6, 2e-6, 1.5e-6, 1e-6, 7e-7, 5e-7, 3e-7, 1e-7),
        "DOP853": (1e-5,) if quick else (3e-5, 2e-5, 1.5e-5, 1e-5, 7e-6, 5e-6, 3e-6, 1e-6),
        "LSODA": (2e-6,) if quick else (1e-5, 5e-6, 4e-6, 3e-6, 2.5e-6, 2e-6, 1.5e-6, 1e-6, 5e-7, 3e-7),
    }
    for method, rtols in scipy_rtols.items():
        for rtol in rtols:
            rows.append((f"scipy {method}", f"rtol {rtol:g}", ("scipy", method, rtol)))
    return rows


def time_at_error(rows, family: str, target: float = TARGET_ERROR) -> float | None:
    """The shortest time of a method's runs whose final error is within ``target`` (None if none is)."""
    ok = [r["wall_s"] for r in rows if r["family"] == family and r["error_m"] <= target]
    return min(ok) if ok else None


def _scaling_world(n: int, seed: int = 7) -> list:
    """n small disc obstacles (r = 0.02 m) on a jittered grid below the particle's first metres of path."""
    rng = np.random.default_rng(seed)
    xs = np.arange(-2.6, 2.61, 0.11)
    ys = np.arange(-2.6, 1.21, 0.11)
    cells = [(x, y) for x in xs for y in ys if np.hypot(x, y) < 2.7 and np.hypot(x, y) > 0.3]
    pick = rng.permutation(len(cells))[:n]
    out = []
    for i in pick:
        x, y = cells[i]
        jx, jy = rng.uniform(-0.02, 0.02, size=2)
        out.append(Disc([float(x + jx), float(y + jy)], 0.02))
    if len(out) < n:
        raise ValueError(f"the scaling world holds at most {len(out)} obstacles")
    return out


def _linear_fit(x, y) -> dict:
    x, y = np.asarray(x, float), np.asarray(y, float)
    b, a = np.polyfit(x, y, 1)
    pred = a + b * x
    r2 = 1.0 - np.sum((y - pred) ** 2) / np.sum((y - y.mean()) ** 2)
    return {"intercept_s": float(a), "slope_s_per_unit": float(b), "r_squared": float(r2),
            "loglog_slope": float(np.polyfit(np.log(x), np.log(y), 1)[0])}


def scaling(base, quick: bool, repeats: int) -> dict:
    """The fast path's wall time against the number of obstacles (10 s simulated) and the simulated time,
    with linear fits."""
    config = _config("runge_kutta5", None, 2 * math.pi / base.esc.omega / 6)
    counts = (5, 50, 200) if quick else (5, 50, 100, 200, 300, 500)
    rows_n = []
    for n in counts:
        sc = dataclasses.replace(base, world=dataclasses.replace(base.world, obstacles=_scaling_world(n)))
        validate(sc)
        r = run_drake(sc, 10.0, "fast", config, repeats)
        with np.errstate(over="ignore", under="ignore"):
            beta = sc.make_obstacle_map().beta(*sc.start)
        rows_n.append({"obstacles": n, "simulated_s": 10.0, "wall_s": r["wall_s"], "setup_s": r["setup_s"],
                       # the product of n betas leaves float64 for the largest worlds; the timing
                       # evaluates every factor all the same
                       "beta_finite_at_start": bool(np.isfinite(beta) and beta > 0)})
    durations = (60.0, 120.0, 240.0) if quick else (60.0, 120.0, 240.0, 420.0, 600.0)
    rows_t = []
    for d in durations:
        r = run_drake(base, d, "fast", config, repeats)
        rows_t.append({"simulated_s": d, "wall_s": r["wall_s"]})
    return {
        "integrator": "runge_kutta5 fixed T/6",
        "obstacles": {"rows": rows_n, "fit": _linear_fit([r["obstacles"] for r in rows_n], [r["wall_s"] for r in rows_n])},
        "simulated_time": {"rows": rows_t, "fit": _linear_fit([r["simulated_s"] for r in rows_t], [r["wall_s"] for r in rows_t])},
    }


def discrete_row(base, duration: float, ref: np.ndarray, repeats: int) -> dict:
    """The sampled ESC's row: its real-time factor and its distance to the continuous loop's reference."""
    sc = dataclasses.replace(base, esc=dataclasses.replace(base.esc, loop=Sampled(10.0)))
    r = run_drake(sc, duration, "fast", SimulatorConfig(), repeats)
    return {
        "family": "drake discrete ESC",
        "label": "omega_s = 10 omega (a different model: error is its distance to the continuous loop)",
        "wall_s": r["wall_s"],
        "setup_s": r["setup_s"],
        "evaluations": 0,
        "error_m": float(np.hypot(*(r["p_hat"] - ref))),
        "realtime_factor": duration / r["wall_s"],
    }


# -- every scenario as ``navesc run`` runs it ---------------------------------------------------------------


def scenario_rates(names=None, progress=None) -> list[dict]:
    """Each bundled scenario (or ``names``) run as ``navesc run NAME`` runs it: the default path, its own
    duration, SimulatorConfig and logging. The wall time is the simulation's, as summary.json reports it
    (building the compiled loop included; loading and writing the outputs not)."""
    from ..config.loading import bundled_scenarios
    from ..sim.simulation import simulate

    rows = []
    for name in names or bundled_scenarios():
        sc = load_scenario(name)
        result = simulate(sc)
        run = result.summary["run"]
        simulated = float(result.t[-1])  # a run that stops (a collision, the goal held) simulates less
        rows.append({"scenario": name, "robot": type(sc.robot).__name__,
                     "map": sc.detection.name if sc.has_online_map else "known",
                     "loop": type(sc.esc.loop).__name__, "path": run["implementation"],
                     "simulated_s": simulated, "wall_s": run["wall_time_s"],
                     "realtime_factor": simulated / run["wall_time_s"], "steps": run["steps"],
                     "derivative_evaluations": run["derivative_evaluations"]})
        if progress:
            progress(f"{name:28s} {rows[-1]['path']:8s} {rows[-1]['wall_s']:7.3f} s  {rows[-1]['realtime_factor']:6.0f}x")
    return rows


# -- the public simulate() against scipy, both logging -----------------------------------------------------


def _logged_plan(quick: bool, omega: float):
    T = 2 * math.pi / omega
    project = []
    for acc in (1e-6, 1e-8, 1e-9) if quick else (3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 3e-10):
        for step in (0.02, 0.05):
            project.append((f"RK5 accuracy {acc:g}, max step {step:g}", _config("runge_kutta5", acc, step)))
    # fixed steps down to T/24, so that this grid too reaches below 1e-6 m (T/20: 5.8e-7 m), as the
    # tolerance grids on both sides do
    for n in (6,) if quick else (5.25, 6, 7, 8, 10, 12, 16, 20, 24):
        project.append((f"RK5 fixed step T/{n:g}", _config("runge_kutta5", None, T / n)))
    scipy = {
        "RK45": (1e-6, 1e-9) if quick else (3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 3e-10),
        "DOP853": (1e-5, 1e-8) if quick else (3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9),
        "LSODA": (2e-6, 1e-9) if quick else (3e-6, 2e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 3e-10),
    }
    return project, scipy


def logged_comparison(quick: bool = False, duration: float = 60.0, log_period: float = 0.01,
                      progress=None) -> dict:
    """particle_static for ``duration`` s, both sides logging every ``log_period``: the project's public
    ``simulate()`` (building included, the best of 3 calls in this process) over a grid of
    SimulatorConfigs, against scipy's ``solve_ivp`` with ``t_eval`` on the same equations over rtol grids;
    the final error of p_hat against DOP853 at rtol 1e-11. Returns the rows and, at 1e-4 m and at 1e-6 m,
    each side's best time and their ratio."""
    from ..sim.simulation import simulate

    base = dataclasses.replace(load_scenario("particle_static"), log_period=log_period)
    repeats = 1 if quick else 3
    ref = reference_final(base, duration)
    project, scipy = _logged_plan(quick, base.esc.omega)
    rows = []
    for label, config in project:
        sc = dataclasses.replace(base, simulator=config)
        best, result = _best_of(repeats, lambda: simulate(sc, duration=duration))
        rows.append({"family": "simulate()", "label": label, "wall_s": best,
                     "evaluations": result.summary["run"]["derivative_evaluations"], "samples": int(len(result.t)),
                     "error_m": float(np.hypot(*(result.p_hat[-1] - ref)))})
        if progress:
            progress(f"simulate()        {label:34s} {rows[-1]['wall_s']:8.4f} s  error {rows[-1]['error_m']:.2e} m")
    for method, rtols in scipy.items():
        for rtol in rtols:
            r = run_scipy(base, duration, method, rtol, repeats, t_eval=log_times(duration, log_period))
            rows.append({"family": f"scipy {method}", "label": f"rtol {rtol:g}", "wall_s": r["wall_s"],
                         "evaluations": r["evaluations"], "samples": r["samples"],
                         "error_m": float(np.hypot(*(r["p_hat"] - ref)))})
            if progress:
                progress(f"scipy {method:11s} rtol {rtol:<29g} {r['wall_s']:8.4f} s  error {rows[-1]['error_m']:.2e} m")
    at = {}
    for target in (TARGET_ERROR, TIGHT_ERROR):
        project_best = time_at_error(rows, "simulate()", target)
        scipy_best = min((v for v in (time_at_error(rows, f"scipy {m}", target) for m in scipy) if v is not None),
                         default=None)
        at[f"{target:g}"] = {"project_s": project_best, "scipy_s": scipy_best,
                             "speedup": scipy_best / project_best if project_best and scipy_best else None}
    return {"scenario": "particle_static", "duration_s": duration, "log_period_s": log_period, "rows": rows,
            "at_error": at}


def run_benchmark(quick: bool = False, duration: float = 60.0, with_scaling: bool = True,
                  progress=None, with_scenarios: bool = True, with_logged: bool = True) -> dict:
    """The work-precision benchmark on particle_static: every Drake path and integrator against scipy's
    solve_ivp on the same equations; the public ``simulate()`` against scipy with both sides logging
    (``logged_comparison``); the real-time factor of every bundled scenario (``scenario_rates``).

    Returns:
        A dict of rows, the time at 1e-4 m per method, the headline ratio, and with the flags the scaling
        fits, the logged comparison and the scenario table."""
    base = load_scenario("particle_static")
    repeats = 1 if quick else 3
    ref = reference_final(base, duration)
    rows = []
    entries = plan(quick, base.esc.omega)
    for i, (family, label, spec) in enumerate(entries):
        if spec[0] == "scipy":
            r = run_scipy(base, duration, spec[1], spec[2], repeats)
        else:
            r = run_drake(base, duration, spec[0], spec[1], 1 if spec[0] == "modular" else repeats)
        rows.append({"family": family, "label": label, "wall_s": r["wall_s"], "setup_s": r["setup_s"],
                     "evaluations": r["evaluations"], "error_m": float(np.hypot(*(r["p_hat"] - ref)))})
        if progress:
            progress(f"{family:16s} {label:28s} {r['wall_s']:8.4f} s  error {rows[-1]['error_m']:.2e} m")
    rows.append(discrete_row(base, duration, ref, repeats))
    families = list(dict.fromkeys(r["family"] for r in rows if r["family"] != "drake discrete ESC"))
    at = {f: time_at_error(rows, f) for f in families}
    scipy_best = min((v for f, v in at.items() if f.startswith("scipy") and v is not None), default=None)
    project_best = min((v for f, v in at.items() if f.startswith("drake") and v is not None), default=None)
    out = {
        "scenario": "particle_static",
        "duration_s": duration,
        "quick": quick,
        "target_error_m": TARGET_ERROR,
        "rows": rows,
        "time_at_target_s": at,
        "scipy_best_s": scipy_best,
        "project_best_s": project_best,
        "speedup": (scipy_best / project_best) if scipy_best and project_best else None,
        "discrete_realtime_factor": rows[-1]["realtime_factor"],
    }
    if with_scaling:
        out["scaling"] = scaling(base, quick, repeats)
    if with_logged:
        out["logged"] = logged_comparison(quick, duration, progress=progress)
    if with_scenarios:
        out["scenarios"] = scenario_rates(progress=progress)
    return out
