"""Maps grown from k = 0: why the agent stalled, and the three changes that make it reach.

* phi_0's weight w (``navigation.k0_weight``): phi_0 = w f0 / (w f0 + beta_0) is the k = 1 function of the
  empty map with f0 scaled by w, and its stiffness at the source is 2 q w / beta_0(p_s).
* the far field: for n mapped obstacles and k <= n the obstacles' beta outgrows f0^k and phi stops rising
  with distance from the source; the adaptive policy asks for k >= n + 1.
* the bumpless offset lives in the units of the filter's signal: with the log barrier it is a jump of psi,
  so the barrier keeps its pole at phi = 1.
"""

import dataclasses
import math

import numpy as np
import pytest

from navesc_drake.config.sweep_spec import load_sweep
from navesc_drake.model.detection import Proximity
from navesc_drake.model.disc import DiscObstacle, DiscWorkspace
from navesc_drake.model.k_policy import Adaptive, Increment, adaptive_k, local_minima
from navesc_drake.model.log_barrier import psi
from navesc_drake.model.navigation import ObstacleMap, grad_phi_at, phi_at, phi_value
from navesc_drake.model.online_map import OnlineMap
from navesc_drake.model.source_field import SourceField
from navesc_drake.model.world import World
from navesc_drake.sim.simulation import simulate

FIELD = SourceField((1.0, 1.0), (0.0, 0.0))
NEAR = (DiscObstacle((0.6, 0.0), 0.15), DiscObstacle((-0.4, 0.5), 0.15), DiscObstacle((0.0, -0.6), 0.15))


@pytest.mark.parametrize("w", [0.1, 1.0, 3.0])
def test_phi_0_is_the_k1_function_with_f0_scaled_and_its_stiffness_is_proportional_to_w(w):
    ws = DiscWorkspace((0.0, 0.0), 3.0)
    m0 = ObstacleMap(ws, (), 0.0, k0_weight=w)
    m1 = ObstacleMap(ws, (), 1.0)
    x, y = np.meshgrid(np.linspace(-2, 2, 9), np.linspace(-2, 2, 9))
    f0 = FIELD.f0(x, y)
    np.testing.assert_allclose(phi_value(m0, f0, x, y), phi_value(m1, w * f0, x, y), rtol=1e-12)
    # Hessian at the source by central differences of the closed-form gradient: 2 q w / beta_0(p_s) I
    d = 1e-5
    hxx = (grad_phi_at(m0, FIELD, d, 0.0)[0] - grad_phi_at(m0, FIELD, -d, 0.0)[0]) / (2 * d)
    hyy = (grad_phi_at(m0, FIELD, 0.0, d)[1] - grad_phi_at(m0, FIELD, 0.0, -d)[1]) / (2 * d)
    assert hxx == pytest.approx(2.0 * w / 9.0, rel=1e-6) and hyy == pytest.approx(2.0 * w / 9.0, rel=1e-6)


@pytest.mark.parametrize("k, sign", [(2.0, -1), (3.0, 0), (4.0, +1)])
def test_phi_stops_rising_beyond_the_obstacles_unless_k_exceeds_their_number(k, sign):
    """Three obstacles by the source, a workspace so large that beta_0 is nearly constant: beyond them the
    log-slope d log phi / d log d tends to 2 - 2 n / k while beta dominates f0^k (falling for k < n, flat
    for k = n), and stays positive for k = n + 1."""
    m = ObstacleMap(DiscWorkspace((0.0, 0.0), 1000.0), NEAR, k)
    d = np.geomspace(20.0, 60.0, 5)
    u = np.array([math.cos(0.7), math.sin(0.7)])
    phi = phi_at(m, FIELD, d * u[0], d * u[1])
    slope = np.diff(np.log(phi)) / np.diff(np.log(d))
    n = len(NEAR)
    if sign < 0:
        assert np.all(slope < 0) and slope[-1] == pytest.approx(2 - 2 * n / k, abs=0.05)
    elif sign == 0:
        assert np.all(np.abs(slope) < 0.05)
    else:
        assert np.all(slope > 0.3)


def test_the_adaptive_policy_asks_for_k_above_the_number_of_obstacles():
    """The map of random world 0 after its second discovery (the minima check alone picked k = 1 there)."""
    ws = DiscWorkspace((0.0, 0.0), 3.0)
    m = ObstacleMap(ws, (DiscObstacle((1.721, 0.310), 0.210), DiscObstacle((1.077, 1.223), 0.288)), 0.0)
    field = SourceField((1.0, 1.0), (0.274, -0.460))
    assert local_minima(dataclasses.replace(m, k=1.0), field) == []  # k = 1 has no spurious minimum here
    assert adaptive_k(m, field, 0.0, k_above_obstacles=False) == 1.0  # the minima check alone
    assert adaptive_k(m, field, 0.0) == 3.0
    assert adaptive_k(m, field, 0.0, k_max=2) == 2.0  # never above k_max
    assert Adaptive().next_k(m, field) == 3.0  # the default
    assert Adaptive(k_above_obstacles=False).next_k(m, field) == 1.0
    assert Increment().next_k(dataclasses.replace(m, k=1.0), field) == 2.0  # the paper's rule is untouched


@pytest.mark.parametrize("barrier", [False, True])
def test_the_bumpless_offset_is_a_jump_of_the_signal_the_filter_reads(barrier):
    """After a discovery the filter's measurement (phi, or psi(phi), minus the offset) is continuous at
    the robot; with the barrier the offset is a jump of psi, so 1 - phi, the barrier's gap, is untouched."""
    ws = DiscWorkspace((0.0, 0.0), 3.0)
    obstacle = DiscObstacle((1.0, 1.0), 0.25, known=False)
    world = World(ws, (obstacle,))
    rules = OnlineMap(world, ObstacleMap(ws, (), 0.0, k0_weight=1.0), FIELD, Proximity(range=0.5),
                      Adaptive(), bumpless=True, barrier=barrier)
    q = np.array([1.5, 1.6])
    f0 = float(FIELD.f0(*q))
    s0 = rules.initial()
    s1 = rules.discover(s0, [0], 1.0, q, f0)
    old, new = s0.map, s1.map
    assert new.k == 2.0  # one obstacle: k >= n + 1
    signal = (lambda v: float(psi(v))) if barrier else (lambda v: v)
    before = signal(phi_value(old, f0, *q)) - old.offset
    after = signal(phi_value(new, f0, *q)) - new.offset
    assert after == pytest.approx(before, abs=1e-12)
    assert new.offset != 0.0


WORLDS_BEFORE = {  # seed: how it ended before (200 s, k from 0), measured with the paper's phi_0 weight
    0: "k = 1 after a discovery at t = 0: 2.79 m away, wandering over the plateau",
    1: "no discovery, k = 0 throughout: 0.23 m away, the flat phi_0",
    84: "k = 1 after three discoveries: 2.90 m away",
}


@pytest.mark.slow
@pytest.mark.parametrize("seed", sorted(WORLDS_BEFORE))
def test_unknown_worlds_that_failed_now_reach(seed):
    sweep = load_sweep("unknown_worlds")
    r = simulate(sweep.scenario(sweep.points[0], seed))
    s = r.summary
    assert s["reached"] and not s["collided"], WORLDS_BEFORE[seed]
    n = len(s["map"]["discoveries"])
    assert s["map"]["k"] >= n + 1 if n else s["map"]["k"] == 0.0
