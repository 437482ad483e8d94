"""The attenuating dither (``model.attenuation``, ``!Attenuating``): the averaged gain does not depend on the
amplitude, kappa = 0 is an exponential decay, the compiled and modular paths agree, the averaged model's
eigenvalues are the true loop's Floquet exponents, and on particle_static_attenuating the probe comes to
rest at the source no later and no closer to the obstacles than the paper's fixed dither allows."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from pydrake.systems.analysis import SimulatorConfig

from navesc_drake import load_scenario, simulate
from navesc_drake.analysis.floquet import floquet_analysis
from navesc_drake.analysis.linearization import linearize_averaged
from navesc_drake.config.esc import Attenuating
from navesc_drake.errors import ScenarioError
from navesc_drake.model.attenuation import mean_square_of_nu
from navesc_drake.model.averaging import averaged_jacobian_at_source, averaged_matrix
from navesc_drake.systems.esc.attenuating_integrator import AttenuatingIntegrator

TIGHT = SimulatorConfig(integration_scheme="runge_kutta5", accuracy=1e-10, max_step_size=0.005)
OMEGA, ALPHA, C, H_CUT = 40.0, 0.07, -10.0, 20.0


def _with_loop(sc, **kw):
    loop = dataclasses.replace(sc.esc.loop, **kw) if isinstance(sc.esc.loop, Attenuating) else Attenuating(**kw)
    return dataclasses.replace(sc, esc=dataclasses.replace(sc.esc, loop=loop))


def _filtered(y, T, h):
    """The washout s / (s + h) in steady state on a signal periodic in T (its Fourier coefficients)."""
    m = len(y)
    nu = 2 * np.pi * np.fft.rfftfreq(m, T / m)
    return np.fft.irfft(np.fft.rfft(y) * (1j * nu / (1j * nu + h)), m)


@pytest.mark.parametrize("a", [0.07, 0.01, 0.002])
def test_the_scaled_demodulation_averages_to_the_paper_field_at_every_amplitude(a):
    """For a linear map y = g . (p + a z) the period mean of C z nu, nu = (alpha / a) e, is the paper's
    averaged field at alpha, M(alpha) g, whatever a; and the mean of nu^2 is mean_square_of_nu(alpha)."""
    T, m = 2 * math.pi / OMEGA, 4096
    t = np.arange(m) * T / m
    z = np.array([np.sin(OMEGA * t), -np.cos(OMEGA * t)])  # model.dither.dither on an array
    g = np.array([0.3, -0.7])
    nu = (ALPHA / a) * _filtered(a * g @ z, T, H_CUT)
    assert np.allclose((C * z * nu).mean(axis=1), averaged_matrix(OMEGA, ALPHA, C, H_CUT) @ g, rtol=1e-9, atol=1e-12)
    assert (nu * nu).mean() == pytest.approx(mean_square_of_nu(OMEGA, ALPHA, H_CUT, g), rel=1e-9)


def test_the_averaged_gain_is_the_papers_when_scaled_and_shrinks_with_the_floor_when_not():
    """At the source the p_av block is M(alpha) grad^2 phi (the paper's) when scaled, M(alpha_min) grad^2 phi
    when not; (alpha, s) add -lambda and -omega_l."""
    sc = load_scenario("particle_static_attenuating")
    m, loop = sc.make_obstacle_map(), sc.esc.loop
    paper = averaged_jacobian_at_source(OMEGA, ALPHA, C, H_CUT, sc.source.q, m.beta(0.0, 0.0), m.k)
    lin = linearize_averaged(sc)
    assert np.allclose(lin.A[:2, :2], paper, rtol=1e-6) and lin.relative_error < 1e-6
    assert np.allclose(sorted(lin.eigenvalues.real)[:2], sorted([-loop.lpf, -loop.rate]), rtol=1e-6)
    unscaled = linearize_averaged(_with_loop(sc, scaled=False))
    assert np.allclose(unscaled.A[:2, :2], paper * loop.alpha_min / ALPHA, rtol=1e-6)


def test_kappa_zero_is_an_exponential_decay_that_reads_no_measurement():
    """kappa = 0: the probe's radius |q - p_hat| = a(t) = alpha_min + (alpha - alpha_min) exp(-lambda t)."""
    sc = _with_loop(load_scenario("particle_static_attenuating"), kappa=0.0, rate=0.5)
    r = simulate(sc, 4.0)
    radius = np.linalg.norm(r.q - r.p_hat, axis=1)
    expected = 0.002 + (ALPHA - 0.002) * np.exp(-0.5 * r.t)
    assert np.abs(radius - expected).max() < 1e-6


def test_the_reference_velocity_is_the_derivative_of_the_reference():
    """v_ref = p_hat' + a z' + a' z: central differences of q_ref (e held) agree."""
    system = AttenuatingIntegrator(OMEGA, ALPHA, C, 0.002, 30.0, 0.5, 2.0, True, (0.3, 0.4))
    ctx = system.CreateDefaultContext()
    system.get_input_port(0).FixValue(ctx, [0.01])

    def at(t, x):
        ctx.SetTime(t)
        ctx.SetContinuousState(x)
        return (system.GetOutputPort("reference").Eval(ctx).copy(),
                system.GetOutputPort("reference_velocity").Eval(ctx).copy(),
                system.EvalTimeDerivatives(ctx).CopyToVector())

    x, t, d = np.array([0.3, 0.4, 0.03, 1e-4]), 0.37, 1e-6
    _, v, xdot = at(t, x)
    plus, minus = at(t + d, x + d * xdot)[0], at(t - d, x - d * xdot)[0]
    assert np.allclose((plus - minus) / (2 * d), v, rtol=1e-6, atol=1e-8)
    assert np.linalg.norm(at(t, x)[0] - x[:2]) == pytest.approx(0.03, rel=1e-12)


@pytest.mark.parametrize("field, value, problem", [
    ("alpha_min", 0.0, "must be a positive finite number"),
    ("kappa", -1.0, "must be a finite number >= 0"),
    ("rate", float("inf"), "must be a positive finite number"),
    ("lpf", 1e4, "must be at most 1000"),
    ("alpha_min", 0.07, "must be below esc.alpha = 0.07"),
])
def test_a_bad_attenuating_field_is_one_line_naming_it(field, value, problem):
    base = load_scenario("particle_static_attenuating")
    sc = _with_loop(base, **{field: value})
    from navesc_drake.config.validation import validate

    with pytest.raises(ScenarioError) as err:
        validate(sc)
    assert f"esc.loop.{field}" in str(err.value) and problem in str(err.value)


@pytest.mark.slow
@pytest.mark.parametrize("name, start", [("particle_static_attenuating", (0.15, 0.1)),
                                         ("particle_static_attenuating", (0.0, 2.5)),
                                         ("particle_spheres", (0.1, 0.1, -0.1))])
def test_fast_and_modular_agree(name, start):
    """The compiled path is the modular Diagram within 1e-6 m (plane and space)."""
    sc = dataclasses.replace(_with_loop(load_scenario(name)), start=list(start), simulator=TIGHT)
    fast, modular = simulate(sc, 3.0), simulate(sc, 3.0, implementation="modular")
    assert fast.summary["run"]["implementation"] == "fast" and "fallback" not in fast.summary["run"]
    assert np.abs(fast.p_hat - modular.p_hat).max() < 1e-6 and np.abs(fast.q - modular.q).max() < 1e-6


@pytest.mark.slow
@pytest.mark.parametrize("name", ["particle_static_attenuating", "particle_spheres"])
def test_the_averaged_eigenvalues_are_the_floquet_exponents(name):
    """The true loop's Floquet exponents at the source: about -h (the filter) and the averaged model's
    eig(M grad^2 phi), -lambda, -omega_l, each within 2 %; the orbit's amplitude is alpha_min, up to the
    O(alpha^2) Hessian harmonics in nu^2 that the averaged model leaves out (none in the plane for q_x = q_y,
    where the dither circle is a level set; in space the third axis's frequency breaks that)."""
    sc = _with_loop(load_scenario(name))
    lin, fl = linearize_averaged(sc), floquet_analysis(sc)
    exps = fl.exponents[np.lexsort((fl.exponents.imag, fl.exponents.real))]
    assert exps[0].real == pytest.approx(-sc.esc.h, rel=0.05)
    assert np.allclose(exps[1:], lin.eigenvalues, rtol=0.02)
    assert np.allclose(lin.eigenvalues, lin.eigenvalues_closed_form, rtol=1e-6)
    assert fl.orbit_initial_state[fl.state_names.index("alpha")] == pytest.approx(sc.esc.loop.alpha_min, rel=1e-4)


def _measured(sc):
    r = simulate(sc)
    s = r.summary
    return {"radius": float(np.linalg.norm(r.q[-1] - r.p_hat[-1])), "error": s["final_error_m"],
            "reached": s["reached"], "time": s["time_to_reach_s"], "clearance": s["min_clearance_m"]}


@pytest.mark.slow
def test_the_attenuating_dither_stops_at_the_source():
    """particle_static_attenuating: the probe's radius ends below 5 mm, p_hat within 1 cm of the source,
    the least clearance no smaller than particle_static's, the time to reach within 1.5 times its."""
    paper = _measured(load_scenario("particle_static"))
    ours = _measured(load_scenario("particle_static_attenuating"))
    assert paper["radius"] == pytest.approx(ALPHA, rel=1e-6)
    assert ours["radius"] < 5e-3 and ours["error"] < 1e-2 and ours["reached"]
    assert ours["clearance"] >= paper["clearance"]
    assert ours["time"] <= 1.5 * paper["time"]


@pytest.mark.slow
def test_the_open_loop_decay_baseline_misses_what_the_measurement_gets():
    """The amplitude decay that reads no measurement (kappa = 0): with the step shrinking with the amplitude
    (unscaled, as cernml-extremum-seeking's), decaying fast enough to end below 5.4 mm (lambda = 0.02 /s)
    leaves p_hat far from the source at 150 s; with the scaled demodulation and lambda = 0.5 /s (the
    attenuating dither's own rate) it reaches, but passes within 2 cm of an obstacle."""
    base = load_scenario("particle_static_attenuating")
    slow = _measured(_with_loop(base, kappa=0.0, rate=0.02, scaled=False))
    assert slow["radius"] < 5.4e-3 and slow["error"] > 1.0 and not slow["reached"]
    fast = _measured(_with_loop(base, kappa=0.0, rate=0.5))
    assert fast["reached"] and fast["clearance"] < 0.02


@pytest.mark.slow
def test_under_noise_the_measured_amplitude_holds_up_and_the_open_loop_decay_collides():
    """noise_std 0.01 on f0: the attenuating dither's amplitude stays above its floor (the noise in nu^2
    holds it up), it reaches without collision; the open-loop decay to 2 mm in 10 s (lambda = 0.5 /s)
    collides."""
    base = load_scenario("particle_static_attenuating")
    noisy = dataclasses.replace(base, source=dataclasses.replace(base.source, noise_std=0.01))
    r = simulate(noisy)
    radius = np.linalg.norm(r.q - r.p_hat, axis=1)[r.t >= r.t[-1] - 20]
    assert radius.mean() > 4 * base.esc.loop.alpha_min and r.summary["reached"] and not r.summary["collided"]
    decay = simulate(_with_loop(noisy, kappa=0.0, rate=0.5)).summary
    assert decay["collided"] and not decay["reached"]


@pytest.mark.slow
def test_the_averaged_model_follows_the_true_loop_while_the_centre_is_slow_beside_h_a():
    """From the bundled start, integrated independently (scipy), the averaged model on (p_av, a, s) gives
    the true loop's amplitude within 1 % and its centre within 2 mm over the first 5 s, while
    |p_hat'| / (h a) <= 0.17; once the amplitude is at its floor on the plateau that ratio is 0.36 and more,
    and the true centre leaves the averaged one (by over 5 cm at 20 s)."""
    from scipy.integrate import solve_ivp

    from navesc_drake.model.attenuation import averaged_attenuating_field, s_start
    from navesc_drake.model.navigation import grad_phi_at

    sc = load_scenario("particle_static_attenuating")
    m, field, loop = sc.make_obstacle_map(), sc.make_source_field(), sc.esc.loop
    f = averaged_attenuating_field(sc.esc, lambda p: grad_phi_at(m, field, *p), 2)
    x0 = np.r_[sc.start, ALPHA, s_start(loop.alpha_min, ALPHA, loop.kappa)]
    av = solve_ivp(lambda t, x: f(x), (0.0, 20.0), x0, rtol=1e-9, atol=1e-12, dense_output=True).sol
    r = simulate(sc, 20.0)
    radius = np.linalg.norm(r.q - r.p_hat, axis=1)

    def ratio(t):
        i, j = np.searchsorted(r.t, t), np.searchsorted(r.t, t + 1.0)
        return np.linalg.norm(r.p_hat[j] - r.p_hat[i]) / (r.t[j] - r.t[i]) / (H_CUT * radius[i])

    for t in (1.0, 2.0, 5.0):
        i = np.searchsorted(r.t, t)
        assert radius[i] == pytest.approx(av(t)[2], rel=0.01)
        assert np.linalg.norm(r.p_hat[i] - av(t)[:2]) < 2e-3
    assert ratio(5.0) < 0.17 and ratio(8.0) > 0.3
    assert np.linalg.norm(r.p_hat[np.searchsorted(r.t, 20.0) - 1] - av(20.0)[:2]) > 0.05


def test_the_attenuating_loop_refuses_the_gradient_flows_averaged_model_beside_it(tmp_path, capsys):
    """Its average has the amplitude as a state: side by side with the AveragedModel is refused in one line,
    exit 2 (navesc linearize reports the averaged model instead)."""
    from navesc_drake.app.cli import main

    out = tmp_path / "run"
    code = main(["run", "particle_static_attenuating", "--with-averaged", "--out", str(out)])
    lines = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and not out.exists()
    assert len(lines) == 1 and "esc.loop: !Attenuating has no averaged model" in lines[0]


def test_the_attenuating_loop_runs_the_particle_only():
    from navesc_drake.config.validation import validate

    sc = dataclasses.replace(load_scenario("particle_static_attenuating"), robot=load_scenario("mecanum_known").robot)
    with pytest.raises(ScenarioError) as err:
        validate(sc)
    assert "esc.loop" in str(err.value) and "!Attenuating runs the velocity-actuated particle" in str(err.value)
