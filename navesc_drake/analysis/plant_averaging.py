"""The averaged model with a wheeled robot in the loop: the average of the true loop over a dither period.

The paper's averaged field p_av' = M grad phi assumes the sensor reads at the probe reference
q_ref = p_hat + alpha z(omega t). A robot reads where it is: q(t) = its response to q_ref, lagged by the
tracking loop and the wheels, and clipped by its speed and wheel limits. First-order averaging with the
robot in the loop freezes the slow centre p_hat, lets the fast states (the robot's pose and wheel speeds,
the filter's eta) settle on their periodic orbit, and averages the integrator's right-hand side:

    F(p_hat) = (1 / T) int_T C z(omega t + phase) e(t) dt,    T = 2 pi / omega,

so that p_av' = F(p_av). ``averaged_field_with_plant`` computes it by simulating the scenario's own robot
Diagram with the integrator's gain scaled down by 1e-9 (p_hat then moves by less than 1e-9 m over the run)
and averaging C z e over whole periods of the logged orbit. The limits are in it as they act (the
describing function of the saturated robot, not a linearisation where they are inactive).

Near the source F is linear, F(p) ~ A_plant (p - p*), and ``linearize_averaged_with_plant`` takes A_plant
by central differences. Its "effective dither" M_plant = A_plant grad^2 phi(p*)^-1 compares with the paper's
M: for a robot that follows linearly (no limit reached) q = G q_ref with the tracking loop's

    G(s) = (s + k_p) / (tau s^2 + s + k_p)      (v = v_ref + k_p (q_ref - q), wheels lagging 1 / (tau s + 1)),

and M_plant is M with alpha scaled by |G(j omega)| and the filter's lead reduced by arg G(j omega):
M_plant = (C alpha |H| |G| / 2) R(phase - theta_H - theta_G) in the rotation R of ``averaged_matrix``.
The robot's mean position is a state too. Where its limits are reached it is slow: the dither saturates
the speed (the MPO-500's alpha omega = 1.18 m/s against 0.8 m/s), and the tracking loop's incremental gain
falls from k_p = 4 to about 1.2 1/s. With p_hat frozen, the loop's monodromy has a slow pair whose
eigenvectors lie on the robot's x and y (mecanum_known: -1.156 +- 0.048i). ``mean_position_dynamics``
takes it as q_bar' = L (q_bar - p_hat). The sensor's gradient is read at q_bar, so near the source

    d/dt [p_hat; q_bar] = [[0, A_plant], [-L, L]] [p_hat - p*; q_bar - p*],

the averaged model with the plant's state: two slow pairs where the paper's model has one, as the
Floquet exponents of the true loop have.
"""

from __future__ import annotations

import cmath
import dataclasses
import math

import numpy as np

from ..config.esc import Paper
from ..config.obstacles import spec_of
from ..model.averaging import averaged_matrix, hessian_at_source
from ..model.detection import NoDetection

__all__ = ["PlantAveragedLinearization", "averaged_field_with_plant", "linear_tracking_response",
           "linearize_averaged_with_plant", "mean_position_dynamics", "tracking_matrix"]

FROZEN = 1e-9  # the integrator's gain scale that freezes p_hat over the averaging run


def _frozen_scenario(scenario, obstacle_map, p_hat, periods: int, samples_per_period: int):
    """The scenario on a fixed map (``obstacle_map``'s obstacles, known, already inflated) with its source
    standing at its final position, started with the robot and p_hat at ``p_hat``, its integrator's gain
    scaled by FROZEN, the sampled ESC replaced by the continuous loop it averages to."""
    e = scenario.esc
    if e.is_normalized:
        raise ValueError("averaged_field_with_plant: the normalized loop's speed cap is not averaged here")
    T = 2.0 * math.pi / e.omega
    world = dataclasses.replace(scenario.world, obstacles=[spec_of(o) for o in obstacle_map.obstacles])
    final = list(scenario.make_source_field().final_position)  # a moving source: where it ends, still
    source = dataclasses.replace(scenario.source, position=final, waypoints=[], speed=0.0)
    nav = dataclasses.replace(scenario.navigation, k=float(obstacle_map.k), inflation=0.0)
    esc = dataclasses.replace(e, C=e.C * FROZEN, loop=Paper() if e.is_discrete else e.loop)
    robot = dataclasses.replace(scenario.robot, anti_windup=False) if scenario.is_wheeled else scenario.robot
    return dataclasses.replace(scenario, world=world, source=source, navigation=nav, esc=esc, robot=robot,
                               detection=NoDetection(),
                               start=[float(p_hat[0]), float(p_hat[1])], duration=periods * T,
                               log_period=T / samples_per_period, stop_when_reached=False)


def averaged_field_with_plant(scenario, p_hat, obstacle_map=None, periods: int = 20, averaged_periods: int = 5,
                              samples_per_period: int = 64) -> np.ndarray:
    """F(p_hat) (2,) [m/s]: the true loop's integrator right-hand side averaged over ``averaged_periods``
    dither periods of the settled orbit, with p_hat frozen (``periods`` in all, the first ones settling).

    Args:
        scenario: a wheeled-robot (or particle) Scenario, paper's or sampled loop.
        p_hat: where the centre is frozen.
        obstacle_map: the map (default: the scenario's known one).
    """
    from ..sim.simulation import simulate

    obstacle_map = scenario.make_obstacle_map() if obstacle_map is None else obstacle_map
    sc = _frozen_scenario(scenario, obstacle_map, p_hat, periods, samples_per_period)
    r = simulate(sc)
    if r.summary.get("stop_time_s") is not None:
        raise ValueError(f"averaged_field_with_plant: the robot stopped at {r.summary['status']}")
    n = averaged_periods * samples_per_period
    t, e = r.t[-n - 1 : -1], r.e[-n - 1 : -1]  # whole periods, the last sample (a period's repeat) left out
    tau = sc.esc.omega * t + sc.esc.demodulation_phase
    zx, zy = np.sin(tau), -np.cos(tau)  # z(omega t + phase), as ``model.dither`` (numpy here)
    return scenario.esc.C * np.array([np.mean(zx * e), np.mean(zy * e)])


@dataclasses.dataclass
class PlantAveragedLinearization:
    """A_plant by central differences of F at the source, the effective M_plant, the robot's mean-position
    dynamics L, and the 4-state model [[0, A_plant], [-L, L]] with its eigenvalues."""

    A: np.ndarray  # dF/dp_hat with the robot on its orbit about p_hat
    L: np.ndarray  # q_bar' = L (q_bar - p_hat)
    M: np.ndarray  # A grad^2 phi(p*)^-1, the robot loop's averaged-field matrix
    M_paper: np.ndarray  # the paper's M (the sensor at the probe reference)
    source: np.ndarray
    delta: float

    @property
    def eigenvalues(self) -> np.ndarray:
        """Of A (the robot's mean position taken at p_hat)."""
        return np.linalg.eigvals(self.A)

    @property
    def A_full(self) -> np.ndarray:
        """d/dt [p_hat; q_bar] = A_full [p_hat - p*; q_bar - p*]."""
        return np.block([[np.zeros((2, 2)), self.A], [-self.L, self.L]])

    @property
    def eigenvalues_full(self) -> np.ndarray:
        return np.linalg.eigvals(self.A_full)

    @property
    def dither_gain(self) -> float:
        """|M_plant| / |M|: the fraction of the dither amplitude the sensor sees (|G(j omega)| if linear)."""
        return float(math.sqrt(abs(np.linalg.det(self.M)) / abs(np.linalg.det(self.M_paper))))

    @property
    def phase_lag(self) -> float:
        """The rotation from M to M_plant [rad] (-arg G(j omega) if linear; positive: the robot lags)."""
        R = self.M @ np.linalg.inv(self.M_paper)
        return float(math.atan2(R[1, 0] - R[0, 1], R[0, 0] + R[1, 1]))


def linearize_averaged_with_plant(scenario, obstacle_map=None, delta: float = 0.01, **kwargs) -> PlantAveragedLinearization:
    """A_plant = dF/dp_hat at the source (the static or final source position), by central differences of
    ``averaged_field_with_plant`` with step ``delta`` [m]."""
    from .linearization import _central_jacobian, source_time_and_position

    obstacle_map = scenario.make_obstacle_map() if obstacle_map is None else obstacle_map
    if not obstacle_map.k > 0:
        raise ValueError("the map has k = 0 (phi_0 of an empty map): the averaged model is linearised at k > 0")
    _, ps = source_time_and_position(scenario)
    A = _central_jacobian(lambda p: averaged_field_with_plant(scenario, p, obstacle_map, **kwargs), ps, delta)
    e = scenario.esc
    q = scenario.make_source_field().q
    hessian = hessian_at_source(q, float(obstacle_map.beta(ps[0], ps[1])), obstacle_map.k)
    M_paper = averaged_matrix(e.omega, e.alpha, e.C, e.h, e.demodulation_phase)
    L = mean_position_dynamics(scenario, obstacle_map, ps)
    return PlantAveragedLinearization(A, L, A @ np.linalg.inv(hessian), M_paper, ps, delta)


def mean_position_dynamics(scenario, obstacle_map, p_hat, settle_periods: int = 30) -> np.ndarray:
    """L (2, 2) [1/s]: q_bar' = L (q_bar - p_hat), the robot's mean position following a frozen p_hat.

    From the monodromy of the loop with p_hat frozen (on its settled orbit): of its eigenvalues other than
    p_hat's own (multiplier 1), the two whose eigenvectors weigh most on the robot's x and y, as
    L = V diag(log mu / T) V^-1 with V their x, y components."""
    from .floquet import PeriodMap

    sc = _frozen_scenario(scenario, obstacle_map, p_hat, 1, 64)
    period_map = PeriodMap(sc, obstacle_map=obstacle_map)
    x = period_map.initial_guess(p_hat)
    for _ in range(settle_periods):
        x = period_map(x)
    _, D = period_map.monodromy(x)
    mu, vectors = np.linalg.eig(D)
    names = [period_map.state_names[i] for i in period_map.core]
    ix, iy = names.index("x"), names.index("y")
    rate = np.log(mu.astype(complex)) / period_map.T
    moving = np.abs(rate) > 1e-3 * abs(scenario.esc.omega)  # p_hat's frozen modes have mu = 1
    weight = np.where(moving, np.abs(vectors[ix]) ** 2 + np.abs(vectors[iy]) ** 2, -1.0)  # unit eigenvectors
    pick = np.argsort(-weight)[:2]
    V = vectors[[ix, iy]][:, pick]
    L = V @ np.diag(rate[pick]) @ np.linalg.inv(V)
    if np.abs(L.imag).max() > 1e-6 * max(np.abs(L.real).max(), 1e-300):  # not a conjugate pair or two reals
        raise ValueError(f"mean_position_dynamics: no pair of modes on x and y (rates {rate[pick]})")
    return L.real


def linear_tracking_response(tracking_gain: float, time_constant: float, omega: float) -> complex:
    """G(j omega) = (j omega + k_p) / (tau (j omega)^2 + j omega + k_p): the robot's position response to
    its reference where no limit is reached."""
    s = 1j * omega
    return (s + tracking_gain) / (time_constant * s * s + s + tracking_gain)


def tracking_matrix(omega, alpha, C, h, phase, G: complex) -> np.ndarray:
    """M_plant for a robot that follows its reference as q = G q_ref: the paper's M with the dither scaled by
    |G| and the lead reduced by arg G (``averaged_matrix`` with the phase shifted by -arg G)."""
    return abs(G) * averaged_matrix(omega, alpha, C, h, phase - cmath.phase(G))
