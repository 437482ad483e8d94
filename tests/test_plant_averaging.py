"""The averaged model with a wheeled robot in the loop, checked against closed forms where they exist: the
paper's model where the plant is the identity, the linear tracking loop's G(j omega) and poles where no
limit is reached, and the Floquet exponents' structure where the limits act."""

import cmath
import dataclasses

import numpy as np
import pytest

from navesc_drake import load_scenario
from navesc_drake.analysis.floquet import floquet_analysis
from navesc_drake.analysis.linearization import linearize_averaged
from navesc_drake.analysis.plant_averaging import (
    averaged_field_with_plant,
    linear_tracking_response,
    linearize_averaged_with_plant,
    mean_position_dynamics,
    tracking_matrix,
)

pytestmark = pytest.mark.slow  # the whole module: a run of the full suite, not the fast tier


def test_without_a_plant_the_numerical_average_is_the_papers_averaged_model():
    """The particle reads at its probe reference: averaging the true loop over a period with p_hat frozen
    gives the appendix's A = K [I + (h/omega) J] grad^2 phi(p*) (to the O(alpha^2) and O(delta^2) terms)."""
    sc = load_scenario("particle_static")
    d = 0.005
    A = np.column_stack([(averaged_field_with_plant(sc, np.array(e) * d) - averaged_field_with_plant(sc, -np.array(e) * d))
                         / (2 * d) for e in ((1.0, 0.0), (0.0, 1.0))])
    closed = linearize_averaged(sc).A_closed_form
    assert np.linalg.norm(A - closed) < 0.01 * np.linalg.norm(closed)


@pytest.fixture(scope="module")
def unsaturated():
    """mecanum_known with alpha = 0.05: the dither's speed alpha omega = 0.39 m/s stays below the 0.8 m/s
    limit, so the robot follows its reference linearly."""
    base = load_scenario("mecanum_known")
    return dataclasses.replace(base, esc=dataclasses.replace(base.esc, alpha=0.05))


def test_where_no_limit_is_reached_the_plant_acts_as_its_linear_response(unsaturated):
    sc = unsaturated
    lin = linearize_averaged_with_plant(sc)
    e, r = sc.esc, sc.robot
    G = linear_tracking_response(r.tracking_gain, r.time_constant, e.omega)
    M = tracking_matrix(e.omega, e.alpha, e.C, e.h, e.demodulation_phase, G)
    assert np.linalg.norm(lin.M - M) < 1e-3 * np.linalg.norm(M)
    assert lin.dither_gain == pytest.approx(abs(G), rel=1e-3)
    assert lin.phase_lag == pytest.approx(-cmath.phase(G), abs=1e-3)
    # the mean position follows with the tracking loop's slower pole, a root of tau s^2 + s + k_p
    poles = np.roots([r.time_constant, 1.0, r.tracking_gain])
    L = mean_position_dynamics(sc, sc.make_obstacle_map(), lin.source)
    assert np.linalg.eigvals(L) == pytest.approx(np.full(2, poles.real.max()), rel=1e-4)


def test_where_the_dither_saturates_the_robot_its_mean_position_is_a_slow_state():
    """The bundled MPO-500: alpha omega = 1.18 m/s against 0.8 m/s. The sensor sees less of the dither and
    later; the mean position follows at about 1.2 1/s, as slow as the ESC, and the model with it has two slow
    pairs, as the true loop's Floquet exponents have (the paper's model, one)."""
    sc = load_scenario("mecanum_known")
    lin = linearize_averaged_with_plant(sc)
    assert 0.4 < lin.dither_gain < 0.8 and lin.phase_lag > -cmath.phase(
        linear_tracking_response(sc.robot.tracking_gain, sc.robot.time_constant, sc.esc.omega))
    rates = np.linalg.eigvals(lin.L)
    assert np.all((-2.0 < rates.real) & (rates.real < -0.5))
    full = lin.eigenvalues_full
    assert len(full) == 4 and np.all(full.real < 0) and np.sum(np.abs(full.imag) > 0.3) == 4
    floquet = floquet_analysis(sc).exponents
    slow = floquet[np.abs(floquet) < 1.5]
    assert len(slow) == 4 and np.sum(np.abs(slow.imag) > 0.3) == 4  # two slow pairs in the true loop too
    assert len(linearize_averaged(sc).eigenvalues) == 2
