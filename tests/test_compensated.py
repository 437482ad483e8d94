"""The phase-compensated demodulation (z(omega t + atan(h/omega))): its averaged model K' grad phi, the true
loop against it, the gradient-flow path, and Theorem 1's key step (d beta/dt > 0 on every boundary) for
the averaged flow of every loop on every bundled world."""

import dataclasses
import math

import numpy as np
import pytest

from navesc_drake import bundled_scenarios, load_scenario, simulate, simulate_side_by_side
from navesc_drake.analysis.gradient_flow import gradient_flow_path
from navesc_drake.analysis.linearization import linearize_averaged
from navesc_drake.model.averaging import averaged_gain, averaged_matrix, compensated_gain
from navesc_drake.model.navigation import ObstacleMap, grad_phi_at
from navesc_drake.systems import AveragedModel

pytestmark = pytest.mark.slow  # the whole module: a run of the full suite, not the fast tier


def test_compensated_averaged_matrix_is_a_pure_gain():
    omega, alpha, C, h = 40.0, 0.07, -10.0, 20.0
    M = averaged_matrix(omega, alpha, C, h, math.atan2(h, omega))
    Kc = C * alpha * omega / (2 * math.sqrt(omega**2 + h**2))
    assert compensated_gain(omega, alpha, C, h) == pytest.approx(Kc, rel=1e-15)
    np.testing.assert_allclose(M, Kc * np.eye(2), atol=1e-15)
    # K' = K sqrt(1 + h^2 / omega^2): the paper's gain times the norm of its I + (h/omega) J
    assert Kc == pytest.approx(averaged_gain(omega, alpha, C, h) * math.hypot(1, h / omega), rel=1e-14)
    # the general formula at phase 0 is the paper's K [I + (h/omega) J]
    J = np.array([[0.0, 1.0], [-1.0, 0.0]])
    np.testing.assert_allclose(averaged_matrix(omega, alpha, C, h, 1e-300), averaged_matrix(omega, alpha, C, h), rtol=1e-12)
    np.testing.assert_allclose(averaged_matrix(omega, alpha, C, h), averaged_gain(omega, alpha, C, h) * (np.eye(2) + 0.5 * J))


def test_compensated_averaged_model_system_descends_the_gradient():
    sc = load_scenario("particle_static_compensated")
    e = sc.esc
    sys = AveragedModel(e.omega, e.alpha, e.C, e.h, phase=e.demodulation_phase)
    ctx = sys.CreateDefaultContext()
    g = np.array([0.3, -0.4])
    sys.get_input_port(0).FixValue(ctx, g)
    v = sys.EvalTimeDerivatives(ctx).CopyToVector()
    np.testing.assert_allclose(v, compensated_gain(e.omega, e.alpha, e.C, e.h) * g, rtol=1e-12)


def test_linearisation_at_the_source_has_real_eigenvalues():
    lin = linearize_averaged(load_scenario("particle_static_compensated"))
    assert lin.relative_error < 1e-8
    assert np.abs(lin.eigenvalues.imag).max() < 1e-12 and np.all(lin.eigenvalues.real < 0)
    np.testing.assert_allclose(lin.eigenvalues, lin.eigenvalues_closed_form, rtol=1e-8)


@pytest.fixture(scope="module")
def compensated_run():
    return simulate(load_scenario("particle_static_compensated"))


def test_compensated_loop_follows_the_gradient_flow(compensated_run):
    """p_hat stays within 5 cm of the true gradient-flow path (measured 1.7 cm) until it reaches the source;
    the paper's loop, turned by 26.6 deg, passes 1.3 m from it."""
    r = compensated_run
    sc = r.scenario
    path = gradient_flow_path(sc.make_obstacle_map(), sc.make_source_field(), sc.start, step=0.001)
    keep = r.t <= r.summary["time_to_reach_s"]
    d = np.array([np.min(np.hypot(*(path - p).T)) for p in r.p_hat[keep][::5]])
    assert r.summary["reached"] and not r.summary["collided"]
    assert d.max() < 0.05
    paper = simulate(load_scenario("particle_static"))
    keep = paper.t <= paper.summary["time_to_reach_s"]
    assert max(np.min(np.hypot(*(path - p).T)) for p in paper.p_hat[keep][::25]) > 1.0


def test_compensated_true_loop_tracks_its_averaged_model():
    """As the paper's loop: within 1 cm of the averaged model over 20 s (both measured 1.9 mm), and the
    same O(epsilon) offset at the start."""
    r = simulate_side_by_side(load_scenario("particle_static_compensated"), duration=20.0)
    assert r.deviation.max() < 0.01
    assert np.hypot(*(r.p_av[-1] - r.p_av[0])) > 0.5


def _boundary_cosines(obstacle_map, field, M, offset=1e-5, n=48):
    """cos of the angle between grad beta_i and the averaged velocity M grad phi, just outside every
    obstacle's boundary and just inside the wall (d beta/dt > 0 means the cosine is positive)."""
    out = []
    shapes = [(o, +1.0) for o in obstacle_map.obstacles] + [(obstacle_map.workspace, -1.0)]
    for shape, sign in shapes:
        c = np.array(shape.center)
        if len(c) == 2:
            pts = shape.outline(n + 1)[:-1]
        else:  # in space: the image c + L u of a Fibonacci lattice u on the unit sphere (a ball's frame)
            i = np.arange(n) + 0.5
            polar, azimuth = np.arccos(1 - 2 * i / n), np.pi * (1 + 5**0.5) * i
            u = np.column_stack([np.cos(azimuth) * np.sin(polar), np.sin(azimuth) * np.sin(polar), np.cos(polar)])
            L = shape.frame()[1] if hasattr(shape, "frame") else shape.radius * np.eye(3)  # the wall: a ball
            pts = c + u @ L.T
        pts = pts + sign * offset * (pts - c) / np.linalg.norm(pts - c, axis=1)[:, None]
        for p in pts:
            g = np.array(grad_phi_at(obstacle_map, field, *p))
            v = M @ g
            gb = np.array(shape.grad_beta(*p))
            if np.linalg.norm(v) == 0:
                continue
            out.append(float(gb @ v / (np.linalg.norm(gb) * np.linalg.norm(v))))
    return np.array(out)


@pytest.mark.parametrize("name", bundled_scenarios())
def test_averaged_flow_leaves_every_boundary(name):
    """Theorem 1's key step: on every boundary (every real obstacle of the world, inflated as the map holds
    it, and the wall) the averaged flow has d beta/dt > 0, for the paper's loop, the normalized loop (the
    same direction) and the compensated one. Near a boundary grad phi is along -grad beta, so the cosine is
    that of the skew rotation, cos(atan(h/omega)), for the paper's demodulation, and 1 compensated."""
    sc = load_scenario(name)
    world = sc.make_world()
    k = max(sc.navigation.k, 2.0)
    m = ObstacleMap(world.workspace, tuple(dataclasses.replace(o, known=True).inflated(sc.navigation.inflation)
                                          for o in world.obstacles), k)
    e = sc.esc
    for phase, expected in ((0.0, 1 / math.hypot(1, e.h / e.omega)), (math.atan2(e.h, e.omega), 1.0)):
        # in space the third axis (no skew) adds cosines up to 1 on normals out of the dither's plane
        # (compensated, the third axis has its own lead atan(h / omega_3))
        phase3 = math.atan2(e.h, 1.5 * e.omega) if phase else 0.0
        M = averaged_matrix(e.omega, e.alpha, e.C, e.h, phase, sc.dimension, phase3)
        cos = _boundary_cosines(m, sc.make_source_field(), M)
        assert len(cos) > 0 and cos.min() > 0
        if sc.dimension == 2:
            assert cos == pytest.approx(np.full_like(cos, expected), abs=2e-3)
        else:
            assert cos.min() >= expected - 2e-3 and cos.max() <= 1.0 + 1e-12
