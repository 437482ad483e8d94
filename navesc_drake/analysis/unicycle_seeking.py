"""The unicycle forward-speed seekers (``!ForwardSpeed``, ``!NewtonForwardSpeed``) near the source: their
averaged model's prediction (``model.unicycle_seeking``: the rate k, the eigenvalues in the coordinates
turning with the heading, d*, the axle's ring) beside the Floquet exponents of the true loop, and a run of
the loop that records d(t).

The true loop (plant, washout, d) is periodic in t with period T = 2 pi / omega0 when omega / omega0 is a
whole number: theta = theta0 + omega0 t turns once in T, and the dither turns omega / omega0 times. Its
periodic orbit near the source is found by shooting on every state but theta (theta0 held: a turn of the
whole orbit about the source is another orbit of an isotropic field, multiplier 1), with the monodromy from
the AutoDiffXd-converted Diagram (as ``analysis.floquet``). The averaged eigenvalues are those of the
turning coordinates; the fixed frame's differ by +- j omega0, which a period T = 2 pi / omega0 does not see
(log(mu) / T is defined modulo j omega0): the real parts compare directly.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig

from ..config.esc import NewtonForwardSpeed
from ..model.unicycle_seeking import averaged_eigenvalues, averaged_rate, lag_factors, newton_d_star, ring_radius
from ..sim.ring import measured_curvature as _curvature
from ..wiring.diagrams import build_diagram
from .floquet import FloquetAnalysis, _Flow, _set_state, _state_values
from .linearization import source_time_and_position

__all__ = ["RingPrediction", "SeekerFloquet", "SeekerPrediction", "measured_ring", "record_run", "reproduction",
           "ring_floquet", "ring_prediction", "seeker_floquet",
           "seeker_prediction", "settling_time", "with_curvature"]


@dataclasses.dataclass
class SeekerPrediction:
    """The averaged model of a forward-speed seeker at the source."""

    H: float  # the measured map's curvature at the source (isotropic)
    k: float  # the averaged rate of the centre along the heading [1/s]
    eigenvalues: tuple  # of A = [[-k, omega0], [-omega0, 0]]
    d_star: float  # d's averaged equilibrium (1 for the gradient law)
    ring_radius: float  # the axle's circle about the source, k s / omega0 [m]
    kappa: tuple  # (kappa1, kappa2): the wheel lag's and the washout's factors


def seeker_prediction(scenario) -> SeekerPrediction:
    """The averaged model's k, eigenvalues, d* and ring radius for ``scenario``'s seeker at its source."""
    e, loop, robot = scenario.esc, scenario.esc.loop, scenario.robot
    H = _curvature(scenario)
    newton = isinstance(loop, NewtonForwardSpeed)
    kappa = lag_factors(e.omega, e.h, robot.time_constant)
    k = averaged_rate(e.C, e.alpha, H, e.omega, e.h, robot.time_constant, newton, loop.omega0)
    d_star = newton_d_star(H, e.omega, e.h, robot.time_constant, loop.omega0) if newton else 1.0
    return SeekerPrediction(H, k, averaged_eigenvalues(k, loop.omega0), d_star,
                            ring_radius(k, loop.omega0, robot.sensor_offset), kappa)


class SeekerFloquet(FloquetAnalysis):
    """A seeker's FloquetAnalysis: the orbit's start, the state names, the monodromy, multipliers, exponents
    log(mu) / T and the shooting's residuals, with the exponents matched to the averaged eigenvalues."""

    def matching(self, predicted, omega0: float) -> np.ndarray:
        """For each predicted (averaged) eigenvalue the exponent nearest it, the imaginary parts compared
        modulo omega0 (the period 2 pi / omega0 aliases them)."""
        def distance(x, lam):
            gap = (x.imag - lam.imag + omega0 / 2.0) % omega0 - omega0 / 2.0
            return abs(x.real - lam.real) + abs(gap)
        finite = [x for x in self.exponents if np.isfinite(x)]
        return np.array([min(finite, key=lambda x: distance(x, lam)) for lam in predicted])


class _PeriodMap(_Flow):
    """The loop's flow over one period T from t = 0 (fixed-step RK3, at most 1.5 wheel lags a step: within
    RK3's stability, 2.5), in float and in AutoDiffXd."""

    def __init__(self, scenario, steps_per_period: int):
        self.scenario = scenario
        self.T = scenario.esc.loop_period()
        self.built = build_diagram(scenario, with_loggers=False)
        super().__init__(self.built.diagram, self.T,
                         max(steps_per_period, math.ceil(self.T / (1.5 * scenario.robot.time_constant))))
        ctx = self.diagram.CreateDefaultContext()
        n = len(_state_values(ctx))
        _set_state(ctx, np.arange(n, dtype=float))
        plant = self.built.loop.plant.plant.GetMyContextFromRoot(ctx)
        labels = {0: "x", 1: "y", 2: "theta", 3: "w_L", 4: "w_R"}
        names = {int(v): labels.get(i, f"plant_{i}") for i, v in enumerate(_state_values(plant))}
        names[int(_state_values(self.built.loop.filter.GetMyContextFromRoot(ctx))[0])] = "eta"
        for v in _state_values(self.built.loop.esc.GetMyContextFromRoot(ctx)):
            names[int(v)] = "d"
        self.names = [names[i] for i in range(n)]
        self.theta = self.names.index("theta")


def _orbit_guess(pm: _PeriodMap, prediction: SeekerPrediction) -> np.ndarray:
    """The axle at the source, heading theta0, the wheels at their command, eta = 0, d = d*."""
    sc, e = pm.scenario, pm.scenario.esc
    ctx = pm.diagram.CreateDefaultContext()
    x = _state_values(ctx).copy()
    source = source_time_and_position(sc)[1]
    x[pm.names.index("x")], x[pm.names.index("y")] = source
    drive = sc.robot.drive()
    wheels = drive.wheel_speeds(e.alpha * e.omega, e.loop.omega0)
    x[pm.names.index("w_L")], x[pm.names.index("w_R")] = wheels
    x[pm.names.index("eta")] = 0.0  # J's minimum (shooting finds its mean on the orbit)
    if "d" in pm.names:
        x[pm.names.index("d")] = prediction.d_star
    return x


def seeker_floquet(scenario, steps_per_period: int = 1500, tol: float = 1e-9, max_iter: int = 10) -> SeekerFloquet:
    """The periodic orbit of the true loop near the source by shooting (theta0 held) and its Floquet
    exponents over T = 2 pi / omega0 (``scenario.esc.loop.omega0`` must divide ``esc.omega``). The fixed
    RK3 step is at most 1.5 wheel lags (within RK3's stability, 2.5)."""
    e = scenario.esc
    ratio = e.omega / e.loop.omega0
    if abs(ratio - round(ratio)) > 1e-9:
        raise ValueError(f"omega / omega0 = {ratio:g} is not a whole number: the loop is not periodic in t")
    pm = _PeriodMap(scenario, steps_per_period)
    x = _orbit_guess(pm, seeker_prediction(scenario))
    free = [i for i in range(len(x)) if i != pm.theta]
    residuals = []
    for _ in range(max_iter):
        xT, M = pm.monodromy(x)
        r = xT - x
        r[pm.theta] -= 2.0 * math.pi * math.copysign(1.0, e.loop.omega0)
        residuals.append(float(np.linalg.norm(r[free])))
        if residuals[-1] < tol:
            break
        step = np.linalg.lstsq((M - np.eye(len(x)))[np.ix_(free, free)], r[free], rcond=None)[0]
        x[free] = x[free] - step
    return SeekerFloquet.of(pm.T, x, pm.names, M, residuals, descending=True)  # the wheels' mu underflow to 0


def record_run(scenario, duration: float, dt: float = 0.002, every: int = 10) -> dict:
    """The modular loop from t = 0 with a fixed RK3 step ``dt``: {"t", "pose", "p_hat", "d"} every
    ``every`` steps (d is 1 for the gradient law)."""
    built = build_diagram(scenario, with_loggers=False)
    sim = Simulator(built.diagram)
    ApplySimulatorConfig(SimulatorConfig(integration_scheme="runge_kutta3", max_step_size=dt,
                                         use_error_control=False), sim)
    ctx = sim.get_mutable_context()
    esc, plant = built.loop.esc, built.loop.plant
    has_d = esc.HasOutputPort("d")
    out = {"t": [], "pose": [], "p_hat": [], "d": []}
    sim.Initialize()
    for t in np.arange(0.0, duration + 0.5 * dt * every, dt * every):
        sim.AdvanceTo(float(t))
        out["t"].append(ctx.get_time())
        out["pose"].append(plant.pose.Eval(plant.plant.GetMyContextFromRoot(ctx)).copy())
        out["p_hat"].append(esc.GetOutputPort("p_hat").Eval(esc.GetMyContextFromRoot(ctx)).copy())
        out["d"].append(esc.GetOutputPort("d").Eval(esc.GetMyContextFromRoot(ctx))[0] if has_d else 1.0)
    return {k: np.asarray(v) for k, v in out.items()}


def with_curvature(scenario, H: float):
    """``scenario`` with the quadratic field's curvature H on both axes (q = H / 2)."""
    return dataclasses.replace(scenario, source=dataclasses.replace(scenario.source, q=[H / 2.0, H / 2.0]))


def settling_time(t, values, target: float, rel: float = 0.05) -> float:
    """The first time after which ``values`` stay within ``rel`` of ``target`` (inf if they end outside)."""
    outside = np.nonzero(np.abs(np.asarray(values) - target) > rel * abs(target))[0]
    if len(outside) and outside[-1] == len(t) - 1:
        return math.inf
    return float(t[outside[-1] + 1]) if len(outside) else float(t[0])


def reproduction(newton, gradient, curvatures=(0.01, 1.0), duration: float = 60.0, dt: float = 0.002) -> dict:
    """Todorovski and Krstic's comparison: each seeker (the two scenarios) at each curvature H, recorded
    (``record_run``), with the distances of its dither centre and of its axle to x* at 20 s and 60 s and
    d's settling time to within 5 % of 1 / H. The Newton seeker starts from d(0) = d0 H0 / H (H0 = its
    scenario's curvature): with J -> H J, nu -> H nu, d -> d / H the loop is the same, so that run is its
    own (at H = 1 from d(0) = 1 the d equation diverges far from x*, where e is 100 times larger)."""
    out = {}
    for label, scenario in (("newton", newton), ("gradient", gradient)):
        source = source_time_and_position(scenario)[1]
        H0 = _curvature(scenario)
        for H in curvatures:
            sc = with_curvature(scenario, H)
            if isinstance(sc.esc.loop, NewtonForwardSpeed):
                loop = dataclasses.replace(sc.esc.loop, d0=sc.esc.loop.d0 * H0 / H)
                sc = dataclasses.replace(sc, esc=dataclasses.replace(sc.esc, loop=loop))
            rec = record_run(sc, duration, dt)
            dist = np.linalg.norm(rec["p_hat"] - source, axis=1)
            axle = np.linalg.norm(rec["pose"][:, :2] - source, axis=1)
            at = lambda d: {T: float(d[np.argmin(np.abs(rec["t"] - T))]) for T in (20.0, 60.0)}  # noqa: E731
            out[(label, H)] = dict(record=rec, distance=dist, axle_distance=axle, distance_at=at(dist),
                                   axle_distance_at=at(axle), d_settling_s=settling_time(rec["t"], rec["d"], 1.0 / H))
    return out


@dataclasses.dataclass
class RingPrediction:
    """The angular-velocity seeker's averaged ring about the source (``!TurnRate``)."""

    H: float  # the measured map's curvature at the source
    radius: float  # rho* [m], the axle's mean circle
    speed: float  # V_bar = V J0(a |G_tau|), the mean speed along the mean heading [m/s]
    frequency: float  # sqrt(2) V_bar / rho*: the first-order (rho, beta) oscillation about the ring [rad/s]
    effective_offset: float  # R_eff [m]
    matrix: list  # the averaged loop about the ring in (rho, beta, nu) (model.unicycle_seeking.angular_ring_matrix)
    eigenvalues: tuple  # of ``matrix`` (the ring's damped pair, the washout's mode), by real part, largest first


def ring_prediction(scenario) -> RingPrediction:
    """The averaged model of ``!TurnRate``: the mean axle r_bar at V_bar along theta_bar, theta_bar' =
    kappa grad J . n; in polar coordinates about the source (rho, and beta the heading from the outward
    radius) rho' = V_bar cos beta, beta' = sin beta (K rho - V_bar / rho), K = -kappa H: the ring
    rho*^2 = V_bar / K at beta = +-pi/2, and about it the linearisation [[0, -+V_bar], [+-2 K, 0]] with
    eigenvalues +-j sqrt(2 K V_bar) = +-j sqrt(2) V_bar / rho*: neutral to first order. The washout's slow
    part in the turn-rate command couples the washout's state nu in and damps the ring
    (``angular_ring_matrix``): ``eigenvalues`` are that 3 x 3 matrix's."""
    from ..model.unicycle_seeking import angular_ring_matrix, angular_ring_radius, effective_offset, mean_speed_factor

    e, loop, robot = scenario.esc, scenario.esc.loop, scenario.robot
    H = _curvature(scenario)
    rho = angular_ring_radius(e.C, loop.speed, loop.amplitude, H, e.omega, e.h, robot.sensor_offset,
                              robot.time_constant)
    v_bar = loop.speed * mean_speed_factor(loop.amplitude, e.omega, robot.time_constant)
    A = angular_ring_matrix(e.C, loop.speed, loop.amplitude, H, e.omega, e.h, robot.sensor_offset,
                            robot.time_constant)
    eigenvalues = tuple(sorted(np.linalg.eigvals(np.array(A)), key=lambda x: (-x.real, -x.imag))) \
        if math.isfinite(rho) else (math.nan,) * 3
    return RingPrediction(H, rho, v_bar, math.sqrt(2.0) * v_bar / rho,
                          effective_offset(robot.sensor_offset, loop.speed, e.omega, e.h, robot.time_constant),
                          A, eigenvalues)


def measured_ring(t, p_hat, source, t_from: float) -> tuple[float, float]:
    """(mean, spread) of |p_hat - x*| from ``t_from`` on: the ring's measured radius and its wobble
    (max - min)."""
    keep = np.asarray(t) >= t_from
    dist = np.linalg.norm(np.asarray(p_hat)[keep] - np.asarray(source, dtype=float), axis=1)
    return float(dist.mean()), float(dist.max() - dist.min())


def _rotation(pm: _PeriodMap, gamma: float) -> np.ndarray:
    """The Jacobian of turning a state by gamma about the source: the position's 2 x 2 block, 1 elsewhere
    (the heading shifts by gamma)."""
    n = len(pm.names)
    R = np.eye(n)
    ix, iy = pm.names.index("x"), pm.names.index("y")
    c, s = math.cos(gamma), math.sin(gamma)
    R[np.ix_([ix, iy], [ix, iy])] = [[c, -s], [s, c]]
    return R


def _turned(pm: _PeriodMap, x, gamma: float, source) -> tuple[np.ndarray, np.ndarray]:
    """(the state turned by gamma about the source, its derivative in gamma)."""
    ix, iy, ith = pm.names.index("x"), pm.names.index("y"), pm.names.index("theta")
    R = _rotation(pm, gamma)
    rel = np.zeros(len(x))
    rel[[ix, iy]] = x[[ix, iy]] - source
    out = x + (R - np.eye(len(x))) @ rel
    out[ith] = x[ith] + gamma
    d = np.zeros(len(x))
    d[[ix, iy]] = [-math.sin(gamma) * rel[ix] - math.cos(gamma) * rel[iy],
                   math.cos(gamma) * rel[ix] - math.sin(gamma) * rel[iy]]
    d[ith] = 1.0
    return out, d


def ring_floquet(scenario, steps_per_period: int = 400, tol: float = 1e-10, max_iter: int = 12) -> SeekerFloquet:
    """The true loop's orbit on the ring and its Floquet exponents. The loop is periodic with the dither's
    T = 2 pi / omega and turning it about the source is a symmetry (an isotropic field), so the ring is a
    relative periodic orbit: Phi_T(x0) = x0 turned by gamma. Shooting solves for x0 (on the ray y = y*)
    and gamma; the multipliers are the eigenvalues of the turn back by -gamma times the monodromy (one is
    1, the symmetry's)."""
    pm = _PeriodMap(scenario, steps_per_period)
    pred = ring_prediction(scenario)
    source = source_time_and_position(scenario)[1]
    x = _state_values(pm.diagram.CreateDefaultContext()).copy()
    names = pm.names
    x[names.index("x")], x[names.index("y")] = source + [pred.radius, 0.0]
    x[names.index("theta")] = math.pi / 2.0  # the source on the left: counter-clockwise
    x[names.index("w_L")], x[names.index("w_R")] = scenario.robot.drive().wheel_speeds(pred.speed, pred.speed / pred.radius)
    x[names.index("eta")] = pred.H * pred.radius**2 / 2.0
    gamma = pred.speed * pm.T / pred.radius
    free = [i for i in range(len(x)) if i != names.index("y")]
    residuals = []
    for _ in range(max_iter):
        xT, M = pm.monodromy(x)
        turned, d_gamma = _turned(pm, x, gamma, source)
        r = xT - turned
        residuals.append(float(np.linalg.norm(r)))
        if residuals[-1] < tol:
            break
        jac = np.column_stack([(M - _rotation(pm, gamma))[:, free], -d_gamma])
        step = np.linalg.solve(jac, r)
        x[free] -= step[:-1]
        gamma -= step[-1]
    return SeekerFloquet.of(pm.T, x, names, M, residuals, True, _rotation(pm, -gamma) @ M)
