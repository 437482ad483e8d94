"""Linearisation and Floquet analysis beyond the known-map particle: the normalized loop, the sampled ESC
(a discrete monodromy), online maps (the map held at the end of the run) and wheeled robots (their probe
loop), each checked against an independent prediction."""

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

from navesc_drake.analysis.floquet import PeriodMap, floquet_analysis
from navesc_drake.analysis.linearization import linearization_map, linearize_averaged
from navesc_drake.config.esc import Sampled
from navesc_drake.config.loading import load_scenario

pytestmark = pytest.mark.slow  # the whole module: a run of the full suite, not the fast tier


def _slow(exponents, h):
    """The two exponents other than the filter's (the one nearest -h) and, for the normalized loop, -omega_l."""
    ex = np.asarray(exponents)
    fast = ex[np.argmin(np.abs(ex - (-h)))]
    return np.sort_complex(ex[ex != fast])


@pytest.mark.parametrize("ratio", [50.0, 200.0])
def test_the_sampled_monodromy_tends_to_the_continuous_loop(ratio):
    """The sampled probe loop's Floquet exponents (the monodromy of omega_s / omega discrete updates,
    differentiated through each) approach the continuous loop's as omega_s grows: an independent check of
    the discrete machinery against the continuous one."""
    base = load_scenario("particle_static")
    continuous = floquet_analysis(base).exponents
    sampled = floquet_analysis(dataclasses.replace(base, esc=dataclasses.replace(base.esc, loop=Sampled(ratio))))
    assert sampled.state_names == ["eta", "p_hat_x", "p_hat_y"] and sampled.newton_residuals[-1] < 1e-10
    slow_c, slow_s = _slow(continuous, base.esc.h), _slow(sampled.exponents, base.esc.h)
    assert np.abs(slow_s - slow_c).max() <= 20.0 / ratio * np.abs(slow_c).max()  # first order in 1/ratio


def test_the_sampled_monodromy_matches_finite_differences():
    base = load_scenario("particle_static")
    sc = dataclasses.replace(base, esc=dataclasses.replace(base.esc, loop=Sampled(10.0)))
    fl = floquet_analysis(sc)
    pm = PeriodMap(sc, t0=0.0)
    x0 = fl.orbit_initial_state
    _, M = pm.monodromy(x0)
    d = 1e-6
    fd = np.column_stack([(pm(x0 + d * e) - pm(x0 - d * e)) / (2 * d) for e in np.eye(len(x0))])
    assert np.abs(M - fd).max() < 1e-6 * max(1.0, np.abs(M).max())
    np.testing.assert_allclose(M, fl.monodromy, atol=1e-12)


def test_a_robot_with_the_sampled_esc_is_analysed_with_its_plant():
    """The hybrid loop (a continuous plant, a discrete ESC): its exponents hold the plant's own rates."""
    sc = load_scenario("mecanum_known")
    fl = floquet_analysis(sc)
    assert len(fl.state_names) == 10 and fl.newton_residuals[-1] < 1e-9
    g = sc.make_geometry()
    assert np.min(np.abs(fl.exponents - (-1.0 / g.time_constant))) < 1e-3 / g.time_constant
    assert np.min(np.abs(fl.exponents - (-g.heading_gain))) < 0.05 * g.heading_gain
    assert np.all(fl.exponents.real < 0)


def test_the_normalized_loop_linearises_to_its_closed_form():
    """Near the source the speed normalisation is 1 (s* = 0) and grad psi = grad phi / (1 + delta): the
    averaged A is the paper's over (1 + delta), with -omega_l for s; the true loop's slow exponents agree."""
    sc = load_scenario("particle_random_normalized")
    lin = linearize_averaged(sc)
    assert lin.A.shape == (3, 3) and lin.relative_error < 1e-8
    assert np.min(np.abs(lin.eigenvalues - (-sc.esc.loop.speed_filter))) < 1e-9
    fl = floquet_analysis(sc)
    assert fl.state_names == ["eta", "p_hat_x", "p_hat_y", "s"]
    slow, averaged = _slow(fl.exponents, sc.esc.h), np.sort_complex(lin.eigenvalues)
    assert np.abs(slow - averaged).max() <= 0.02 * np.abs(averaged).max()


def test_an_online_map_is_linearised_on_the_map_it_ends_with():
    sc = load_scenario("particle_unknown")
    m, used = linearization_map(sc)
    assert used["k"] == m.k > 0 and used["obstacles"] == len(m.obstacles) == used["discoveries"] >= 3
    lin = linearize_averaged(sc, m)
    assert lin.relative_error < 1e-8 and np.all(lin.eigenvalues.real < 0)
    slow = _slow(floquet_analysis(sc, obstacle_map=m).exponents, sc.esc.h)
    assert np.abs(slow - np.sort_complex(lin.eigenvalues)).max() <= 0.05 * np.abs(lin.eigenvalues).max()
    with pytest.raises(ValueError, match="k = 0"):
        linearize_averaged(sc)  # its initial map, k = 0: phi_0 has no averaged linearisation here


@pytest.mark.parametrize("name", ["mecanum_unknown", "particle_random_normalized"])
def test_cli_linearises_and_says_which_model_and_map(name):
    p = subprocess.run([sys.executable, "-m", "navesc_drake", "linearize", name, "--json"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    data = json.loads(p.stdout)
    wheeled = load_scenario(name).is_wheeled
    assert set(data["model"]) == {"averaged", "floquet"} | ({"averaged_with_plant"} if wheeled else set())
    assert data["map"]["k"] > 0
    eigenvalues = data["averaged_eigenvalues"] + data["floquet_exponents"]
    if wheeled:  # the averaged model with the robot's mean position: four states (every bundled robot's loop)
        assert len(data["averaged_with_plant"]["eigenvalues"]) == 4
        eigenvalues += data["averaged_with_plant"]["eigenvalues"]
    assert all(len(v) == 2 for v in eigenvalues)
    assert all(v[0] < 0 for v in eigenvalues)


def test_a_robot_with_the_continuous_esc_is_analysed_with_its_plant():
    """The whole loop, plant included: the monodromy holds the pose and the wheel speeds, and its exponents
    hold the plant's own rates, predicted independently: the wheels' lag -1/tau and the heading hold
    -k_theta (which the tracking loop does not touch)."""
    from navesc_drake.config.esc import Paper

    base = load_scenario("mecanum_known")
    sc = dataclasses.replace(base, esc=dataclasses.replace(base.esc, loop=Paper()))
    fl = floquet_analysis(sc)
    assert fl.state_names[:3] == ["eta", "p_hat_x", "p_hat_y"] and "theta" in fl.state_names
    assert len(fl.state_names) == 3 + 3 + 4 and fl.newton_residuals[-1] < 1e-9
    g = sc.make_geometry()
    assert np.min(np.abs(fl.exponents - (-1.0 / g.time_constant))) < 1e-3 / g.time_constant
    assert np.min(np.abs(fl.exponents - (-g.heading_gain))) < 0.05 * g.heading_gain
    assert np.all(fl.exponents.real < 0)  # the orbit is stable
