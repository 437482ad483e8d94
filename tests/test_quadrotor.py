"""Drake's own QuadrotorPlant as a robot in space: an LQR about hover tracks the ESC's reference."""

import dataclasses

import numpy as np
import pytest
from pydrake.examples import QuadrotorPlant
from pydrake.systems.analysis import SimulatorConfig

from navesc_drake import load_scenario, parse_scenario, simulate
from navesc_drake.config.robots import Quadrotor
from navesc_drake.errors import ScenarioError
from navesc_drake.wiring.robots import quadrotor_lqr


def test_the_lqr_follows_the_bundled_dither_with_its_stated_gain_and_lag():
    """The closed loop linearised at hover passes the dither at omega = 2 (the pair) with |G| = 1.2 and
    6 degrees of lag, and the third axis at 1.5 omega within 15 degrees: close enough for the ESC."""
    plant = QuadrotorPlant()
    K, u_hover = quadrotor_lqr(plant, Quadrotor())
    assert u_hover == pytest.approx(plant.m() * plant.g() / 4)
    from pydrake.systems.primitives import Linearize

    context = plant.CreateDefaultContext()
    plant.get_input_port(0).FixValue(context, np.full(4, u_hover))
    lin = Linearize(plant, context)
    A = lin.A() - lin.B() @ K
    assert np.all(np.linalg.eigvals(A).real < 0)
    for axis, w, lag in ((0, 2.0, 8.0), (2, 3.0, 15.0)):
        ref = np.zeros(12, complex)
        ref[axis], ref[6 + axis] = 1.0, 1j * w
        G = np.linalg.solve(1j * w * np.eye(12) - A, lin.B() @ K @ ref)[axis]
        assert 1.1 < abs(G) < 1.3 and -lag < np.degrees(np.angle(G)) < 0.0


@pytest.mark.slow
def test_the_quadrotor_reaches_the_source_among_known_spheres_compiled():
    r = simulate(load_scenario("quadrotor_known"))
    s = r.summary
    assert s["run"]["implementation"] == "fast" and s["reached"] and not s["collided"]
    assert s["min_clearance_m"] > 0.2  # the ball of its arm, certified between samples
    assert np.linalg.norm(r.q - r.p_hat, axis=1)[r.t > 60].max() < 0.5  # it circles its reference


@pytest.mark.slow
def test_the_compiled_quadrotor_is_the_modular_one():
    sc = dataclasses.replace(load_scenario("quadrotor_known"), simulator=SimulatorConfig(
        integration_scheme="runge_kutta5", accuracy=1e-10, max_step_size=0.005))
    fast, modular = simulate(sc, 3.0), simulate(sc, 3.0, implementation="modular")
    assert np.abs(fast.q - modular.q).max() < 1e-6 and np.abs(fast.p_hat - modular.p_hat).max() < 1e-6
    assert np.linalg.norm(fast.q[-1] - fast.q[0]) > 0.05  # it flew
    # the attitude (roll, pitch, yaw), logged on both paths from the plant's state x[3:6], agrees too
    assert fast.attitude.shape == modular.attitude.shape == (len(fast.t), 3)
    assert np.abs(fast.attitude - modular.attitude).max() < 1e-6 and np.abs(fast.attitude[:, :2]).max() > 0.05
    assert list(fast.columns())[-3:] == ["roll", "pitch", "yaw"]


def test_a_quadrotor_in_a_planar_world_is_refused_in_one_line():
    with pytest.raises(ScenarioError, match=r"robot: !Quadrotor flies in space"):
        parse_scenario("robot: !Quadrotor {}\n", "q.yaml")
