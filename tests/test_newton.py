"""The Newton-based ESC (``esc.loop: !Newton``): its demodulation recovers the gradient and the Hessian
exactly for a quadratic map (and the package's circle dither could not), Gamma settles to the inverse
Hessian at the source, the averaged rate does not depend on the Hessian (the paper's loop's does), the
averaged model's eigenvalues are the true loop's Floquet exponents, and the fast path is the modular one."""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator, SimulatorConfig

from navesc_drake import load_scenario, parse_scenario, simulate
from navesc_drake.analysis.floquet import floquet_analysis
from navesc_drake.analysis.linearization import linearize_averaged
from navesc_drake.config.esc import Newton, Paper
from navesc_drake.errors import ScenarioError
from navesc_drake.model.averaging import averaged_jacobian_at_source, hessian_at_source
from navesc_drake.model.dither import dither
from navesc_drake.model.newton import (circle_demodulation, gamma_matrix, newton_averaged_eigenvalues,
                                       newton_demodulation, newton_period, newton_perturbation)
from navesc_drake.wiring.diagrams import build_probe_loop

TIGHT = SimulatorConfig(integration_scheme="runge_kutta5", accuracy=1e-10, max_step_size=0.005)
OMEGA, ALPHA, H_CUT = 40.0, 0.07, 20.0


def _filtered(y, T, h):
    """The washout s / (s + h) in steady state on a signal periodic in T (its Fourier coefficients)."""
    m = len(y)
    nu = 2 * np.pi * np.fft.rfftfreq(m, T / m)
    return np.fft.irfft(np.fft.rfft(y) * (1j * nu / (1j * nu + h)), m)


@pytest.mark.parametrize("n", [2, 3])
@pytest.mark.parametrize("h", [0.0, H_CUT])
def test_the_demodulation_recovers_gradient_and_hessian_of_a_quadratic_exactly(n, h):
    """Averaged over the common period, M e = g and N e = H for y = c + a g.S + (a^2/2) S^T H S through
    the filter (h = 0: the paper's M and N; h > 0: each term divided by the filter's response)."""
    T, m = newton_period(OMEGA, n), 8192
    t = np.arange(m) * T / m
    rng = np.random.default_rng(n)
    A = rng.normal(size=(n, n))
    H, g = A + A.T, rng.normal(size=n)
    S = np.array(newton_perturbation(OMEGA, t, n))
    y = 0.3 + ALPHA * g @ S + 0.5 * ALPHA**2 * np.einsum("it,ij,jt->t", S, H, S)
    e = _filtered(y, T, h) if h > 0 else y - y.mean()
    M, N = newton_demodulation(OMEGA, ALPHA, h, t, n)
    assert np.abs([np.mean(Mi * e) for Mi in M] - g).max() < 1e-12
    assert np.abs(np.array(gamma_matrix([np.mean(Ni * e) for Ni in N], n)) - H).max() < 1e-12
    if h == 0.0:  # the paper's N_ii = (16 / a^2)(sin^2 omega_i t - 1/2) on the sine axes
        assert np.allclose(N[0], 16 / ALPHA**2 * (np.sin(OMEGA * t) ** 2 - 0.5), atol=1e-9)


def test_the_circle_dither_carries_the_deviatoric_hessian_only():
    """z = (sin wt, -cos wt): N_circle recovers H - (tr H / 2) I exactly, and for H = c I the response is
    constant (the circle is a level set): no N recovers the trace."""
    T, m = 2 * np.pi / OMEGA, 4096
    t = np.arange(m) * T / m
    z = np.array([np.sin(OMEGA * t), -np.cos(OMEGA * t)])  # model.dither's planar z
    assert tuple(z[:, 7]) == pytest.approx(dither(OMEGA, t[7]))
    H = np.array([[3.0, 0.7], [0.7, 1.2]])
    y = 0.5 * ALPHA**2 * np.einsum("it,ij,jt->t", z, H, z)
    N = np.array([circle_demodulation(OMEGA, ALPHA, ti) for ti in t])
    estimate = np.mean(N * (y - y.mean())[:, None, None], axis=0)
    assert np.abs(estimate - (H - 0.5 * np.trace(H) * np.eye(2))).max() < 1e-12
    iso = 0.5 * ALPHA**2 * np.einsum("it,ij,jt->t", z, 2.5 * np.eye(2), z)
    assert np.ptp(iso) < 1e-15


@pytest.mark.parametrize("field, value, problem", [
    ("K", "-1.0", "K: must be a positive finite number"),
    ("omega_r", ".nan", "omega_r: must be a positive finite number"),
    ("phi_on", "0.5", "phi_on: must be below phi_off"),
    ("K", "1e308", "K: must be at most 1000"),  # the speed cap's norm would overflow and freeze p_hat
    ("gamma0", "1e9", "gamma0: must be at most 1e\\+06"),
])
def test_a_bad_newton_field_is_one_line_naming_it(field, value, problem):
    yaml = QUAD % "1.0, 1.0" + f"esc: {{loop: !Newton {{{field}: {value}}}}}\n"
    with pytest.raises(ScenarioError, match=problem) as err:
        parse_scenario(yaml, "newton.yaml")
    assert "newton.yaml" in str(err.value) and "esc.loop" in str(err.value) and "\n" not in str(err.value)


# -- a quadratic source with no obstacles: phi = f0 / (f0^k + beta_0)^(1/k), beta_0 nearly R^2 ---------------

QUAD = """
name: quadratic
world: {workspace: {center: [0.0, 0.0], radius: 20.0}, obstacles: []}
source: {position: [0.0, 0.0], q: [%s]}
navigation: {k: 6.0}
start: [0.12, 0.09]
duration: 10.0
"""


def _quadratic(q, loop, C=-10.0):
    sc = parse_scenario(QUAD % f"{q}, {q}" + f"esc: {{C: {C}}}\n", "quadratic.yaml")
    return dataclasses.replace(sc, esc=dataclasses.replace(sc.esc, loop=loop), simulator=TIGHT)


def _rate(result, t0, t1):
    """-slope of log |p_hat - p*| over [t0, t1], fitted on every dither period's mean."""
    keep = (result.t >= t0) & (result.t <= t1)
    err = np.log(np.linalg.norm(result.p_hat[keep], axis=1))
    return -np.polyfit(result.t[keep], err, 1)[0]


NEWTON_Q = Newton(K=0.5, omega_r=0.5, gamma0=0.5, max_speed=0.5, phi_on=2.0, phi_off=3.0)  # the gate always on


@pytest.mark.slow
def test_the_newton_rate_does_not_depend_on_the_hessian_and_the_paper_rate_does():
    """H and 100 H: the Newton loop's rate is K for both (averaged model: exactly K), within 10 %; the
    paper's loop's rate is the averaged K_paper eig(H), 100 times larger for 100 H."""
    rates = []
    for q in (1.0, 100.0):
        # the prior Gamma(0) in the scale of 1 / q (from 0.5 I the 100 H loop's first Riccati transient is
        # ripple-dominated: Gamma H^ swings by more than Gamma itself)
        sc = _quadratic(q, dataclasses.replace(NEWTON_Q, gamma0=0.5 / q))
        rates.append(_rate(simulate(sc, 12.0), 5.0, 11.0))
        lin = linearize_averaged(sc)
        assert np.sort(lin.eigenvalues.real)[-1] == pytest.approx(-0.5, rel=1e-6)  # the slowest: -K
    assert rates[0] == pytest.approx(0.5, rel=0.1) and rates[1] == pytest.approx(rates[0], rel=0.1)
    paper = []
    for q, C, window in ((1.0, -10.0, (1.0, 9.0)), (100.0, -0.1, (1.0, 9.0))):  # C scaled so both average
        sc = _quadratic(q, Paper(), C)
        measured = _rate(simulate(sc, 10.0), *window) / abs(C)
        e = sc.esc
        m = sc.make_obstacle_map()
        A = averaged_jacobian_at_source(e.omega, e.alpha, e.C, e.h, sc.source.q, m.beta(0.0, 0.0), m.k)
        predicted = -np.linalg.eigvals(A).real.max() / abs(C)
        assert measured == pytest.approx(predicted, rel=0.1)
        paper.append(measured)
    assert paper[1] / paper[0] == pytest.approx(100.0, rel=0.1)  # per unit gain, the rate scales with H


@pytest.mark.slow
@pytest.mark.parametrize("name, start", [("particle_newton", (0.15, 0.1)),
                                         ("particle_spheres_newton", (0.1, 0.1, -0.1))])
def test_gamma_settles_to_the_inverse_hessian_at_the_source(name, start):
    """From near the source, Gamma(t) of the true loop -> (grad^2 phi(p*))^-1 = beta(p*)^(1/k) / (2 q) I."""
    sc = dataclasses.replace(load_scenario(name), start=list(start))
    built = build_probe_loop(sc)
    sim = Simulator(built.diagram)
    sim.Initialize()
    sim.AdvanceTo(40.0)
    n = sc.dimension
    x = built.loop.esc.GetMyContextFromRoot(sim.get_context()).get_continuous_state_vector().CopyToVector()
    gamma = np.array(gamma_matrix(list(x[n:]), n))
    m = sc.make_obstacle_map()
    expected = np.linalg.inv(hessian_at_source(sc.source.q, m.beta(*np.zeros(n)), m.k))
    assert np.abs(gamma - expected).max() < 0.05 * np.abs(expected).max()
    assert np.linalg.norm(x[:n]) < 5e-3


@pytest.mark.slow
def test_the_averaged_eigenvalues_are_the_floquet_exponents():
    """The true loop's Floquet exponents at the source: -h (the filter) and the averaged Newton loop's
    -K (twice) and -omega_r (three times), each within 10 %."""
    sc = load_scenario("particle_newton")
    lin = linearize_averaged(sc)
    loop = sc.esc.loop
    assert np.allclose(np.sort(lin.eigenvalues.real), newton_averaged_eigenvalues(loop.K, loop.omega_r), rtol=1e-6)
    fl = floquet_analysis(sc)
    exps = np.sort(fl.exponents.real)
    assert exps[0] == pytest.approx(-sc.esc.h, rel=0.1)
    assert np.allclose(exps[1:], np.sort(lin.eigenvalues.real), rtol=0.1)
    assert np.abs(fl.exponents.imag).max() < 1e-6


@pytest.mark.slow
@pytest.mark.parametrize("name, start", [("particle_newton", (0.15, 0.1)),
                                         ("particle_spheres_newton", (0.1, 0.1, -0.1))])
def test_fast_and_modular_agree(name, start):
    """Near the source (the Riccati filter on) the compiled path is the modular Diagram within 1e-6 m."""
    sc = dataclasses.replace(load_scenario(name), start=list(start), simulator=TIGHT)
    fast, modular = simulate(sc, 3.0), simulate(sc, 3.0, implementation="modular")
    assert fast.summary["run"]["implementation"] == "fast" and "fallback" not in fast.summary["run"]
    assert np.abs(fast.p_hat - modular.p_hat).max() < 1e-6 and np.abs(fast.q - modular.q).max() < 1e-6


def test_the_probe_follows_the_newton_perturbation():
    """q = p_hat + alpha S(t) with S = (sin omega t, -cos 1.5 omega t): q(0) = p_hat(0) + (0, -alpha)."""
    assert newton_perturbation(OMEGA, 0.0) == (0.0, -1.0)
    t = 0.0123
    S = newton_perturbation(OMEGA, t, 3)
    assert S == pytest.approx((math.sin(OMEGA * t), -math.cos(1.5 * OMEGA * t), math.sin(2.25 * OMEGA * t)))


def test_the_newton_loop_refuses_the_gradient_flows_averaged_model_beside_it(tmp_path, capsys):
    """Its average is e' = -K e, not the AveragedModel's flow: side by side is refused in one line, exit 2."""
    from navesc_drake.app.cli import main

    out = tmp_path / "run"
    code = main(["run", "particle_newton", "--with-averaged", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and not out.exists()
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "esc.loop: !Newton has no averaged model" in lines[0]
