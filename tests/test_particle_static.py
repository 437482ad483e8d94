"""The paper's first experiment: the ESC loop reaches the static source without touching anything, and the
Drake trajectory agrees with an independent integration of the same equations."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from navesc_drake import simulate

from conftest import independent_phi


def test_reaches_the_source_collision_free(static_run):
    s = static_run.summary
    assert s["reached"]
    assert s["final_error_m"] < 0.05
    assert np.hypot(*static_run.p_hat[-1]) < 0.05
    assert s["min_clearance_m"] > 0.0 and not s["collided"]
    assert s["time_to_reach_s"] is not None and s["time_to_reach_s"] < 150.0
    # every obstacle and the wall are accounted for in the clearance
    assert set(s["min_clearance_by_shape_m"]) == {"wall"} | {f"obstacle_{i}" for i in range(5)}
    assert min(s["min_clearance_by_shape_m"].values()) == pytest.approx(s["min_clearance_m"])


def test_agrees_with_an_independent_integration_to_1cm(static_scenario, static_run):
    """The paper's loop (appendix, Eq. es_ode2) in (p_hat, eta), written here from scratch and integrated
    with scipy's DOP853 at rtol 1e-10."""
    e = static_scenario.esc
    om, al, C, h = e.omega, e.alpha, e.C, e.h
    obs = [(o.center[0], o.center[1], o.radius) for o in static_scenario.world.obstacles]
    R, k = static_scenario.world.workspace.radius, static_scenario.navigation.k

    def rhs(t, s):
        px, py, eta = s
        sn, cs = np.sin(om * t), np.cos(om * t)
        y = independent_phi(px + al * sn, py - al * cs, obs, R, k)
        return [C * sn * (y - eta), -C * cs * (y - eta), h * (y - eta)]

    x0, y0 = static_scenario.start
    y_init = independent_phi(x0, y0 - al, obs, R, k)
    t = static_run.t[static_run.t <= 40.0]
    sol = solve_ivp(rhs, (0, 40.0), [x0, y0, y_init], method="DOP853", rtol=1e-10, atol=1e-12, t_eval=t)
    ref = sol.y[:2].T
    dev = np.hypot(*(static_run.p_hat[: len(t)] - ref).T)
    assert dev.max() < 0.01
    # it moved a long way in those 40 s, so agreement is not trivial
    assert np.hypot(*(ref[-1] - ref[0])) > 0.5
    # the robot is the probe: q = p_hat + alpha z(omega t) all along
    z = np.column_stack([np.sin(om * t), -np.cos(om * t)])
    q_ref = ref + al * z
    assert np.hypot(*(static_run.q[: len(t)] - q_ref).T).max() < 0.01


@pytest.mark.slow
def test_side_by_side_averaged_model_is_the_same_on_both_paths(static_scenario):
    """The averaged model, a group of its own on the compiled path, follows the modular Diagram's to
    1e-9 m (its own smooth flow, integrated on the loop's steps)."""
    from navesc_drake import simulate_side_by_side

    a = simulate_side_by_side(static_scenario, duration=20.0)
    b = simulate_side_by_side(static_scenario, duration=20.0, implementation="modular")
    assert a.summary["run"]["implementation"] == "fast" and a.t.shape == b.t.shape
    assert np.hypot(*(a.p_av[-1] - a.p_av[0])) > 0.5
    assert np.abs(a.p_av - b.p_av).max() < 1e-9
    assert abs(a.summary["averaged_model"]["max_deviation_m"] - b.summary["averaged_model"]["max_deviation_m"]) < 1e-5


def test_probe_sits_on_the_dither_circle(static_run, static_scenario):
    """ParticlePlant commanded with the reference velocity stays at q = p_hat + alpha z(omega t)."""
    e = static_scenario.esc
    t = static_run.t
    z = np.column_stack([np.sin(e.omega * t), -np.cos(e.omega * t)])
    assert np.abs(static_run.q - (static_run.p_hat + e.alpha * z)).max() < 1e-5


def test_logged_phi_and_e_are_consistent(static_run, static_scenario):
    """phi logged is phi at the robot; e = phi - eta starts at 0 (eta(0) = y(0)) and averages to ~0."""
    from navesc_drake.model.navigation import phi_at

    m, f = static_scenario.make_obstacle_map(), static_scenario.make_source_field()
    np.testing.assert_allclose(static_run.phi, phi_at(m, f, static_run.q[:, 0], static_run.q[:, 1]), atol=1e-12)
    assert abs(static_run.e[0]) < 1e-12
    assert np.all((static_run.phi >= 0) & (static_run.phi < 1))


def test_epsilon_and_assumptions_reported(static_run):
    s = static_run.summary
    assert s["epsilon"] == pytest.approx(0.07 * 10 / 40)
    assert all(s["theorem_assumptions"].values())


@pytest.mark.slow
def test_measurement_noise_seeded_and_still_reaching(static_scenario):
    """Gaussian noise of std 1e-3 on the sensed f0 (held 5 ms): the particle still ends within 0.1 m of
    the source, and the run is reproducible from its seed (and differs with another seed)."""
    import dataclasses

    noisy = dataclasses.replace(static_scenario, source=dataclasses.replace(static_scenario.source, noise_std=1e-3))
    a = simulate(noisy)
    assert a.summary["run"]["implementation"] == "fast"  # Drake's RandomSource beside the compiled stages
    assert a.summary["final_error_m"] < 0.1 and not a.summary["collided"]
    b = simulate(noisy, duration=5.0)
    np.testing.assert_array_equal(a.p_hat[: len(b.t)], b.p_hat)
    other = dataclasses.replace(noisy, source=dataclasses.replace(noisy.source, noise_seed=1))
    c = simulate(other, duration=5.0)
    assert np.abs(c.p_hat - b.p_hat).max() > 0
    # the noise is in the measurement: phi logged is phi at the robot under the noisy f0
    clean = simulate(static_scenario, duration=5.0)
    assert 0 < np.abs(b.phi - clean.phi).max() < 0.05
