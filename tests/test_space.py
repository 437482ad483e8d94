"""The loop in space (n = 3): sphere and ellipsoid obstacles, the third dither axis, the 3-D navigation
function, checked against closed forms and against an independent integration of the equations written
here from the paper (numpy and scipy only, no package code)."""

import math

import numpy as np
import pytest
from pydrake.autodiffutils import InitializeAutoDiff
from pydrake.systems.analysis import SimulatorConfig
from scipy.integrate import solve_ivp

from navesc_drake import parse_scenario, simulate
from navesc_drake.errors import ScenarioError
from navesc_drake.model.disc import DiscObstacle, DiscWorkspace
from navesc_drake.model.dither import THIRD_AXIS_RATIO, dither
from navesc_drake.model.ellipsoid import EllipsoidObstacle, rotation_rpy
from navesc_drake.model.navigation import ObstacleMap, grad_phi_at, phi_at
from navesc_drake.model.source_field import SourceField

WORLD = """
name: space
world:
  workspace: {center: [0.0, 0.0, 0.0], radius: 3.0}
  obstacles:
    - !Sphere {center: [-1.0, 0.0, 0.2], radius: 0.25}
    - !Sphere {center: [-0.2, 1.2, -0.3], radius: 0.25}
    - !Ellipsoid {center: [0.8, 1.1, 0.3], semi_axes: [0.4, 0.25, 0.2], rpy_deg: [10.0, 0.0, 30.0]}
source: {position: [0.0, 0.0, 0.0], q: [1.0, 1.0, 1.0]}
esc: {omega: 40.0, alpha: 0.07, C: -10.0, h: 20.0}
navigation: {k: 3.0}
start: [0.6, 1.9, 0.5]
duration: 60.0
"""


def _ellipsoid():
    return EllipsoidObstacle((0.8, 1.1, 0.3), (0.4, 0.25, 0.2), tuple(math.radians(a) for a in (10.0, 0.0, 30.0)))


# -- the shapes ------------------------------------------------------------------------------------------


def test_a_sphere_and_an_ellipsoid_have_their_closed_forms():
    s = DiscObstacle((1.0, -0.5, 0.25), 0.4)
    p = np.array([0.3, 0.2, -0.6])
    assert s.beta(*p) == pytest.approx(np.sum((p - s.center) ** 2) - 0.16, rel=1e-15)
    assert s.signed_distance(*p) == pytest.approx(np.linalg.norm(p - s.center) - 0.4, rel=1e-15)
    assert s.distance_at(*p) == pytest.approx(float(s.signed_distance(*p)), rel=1e-15)
    e = _ellipsoid()
    R = rotation_rpy(*e.rpy)
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-15) and np.linalg.det(R) == pytest.approx(1.0)
    u = R.T @ (p - e.center)  # body coordinates
    assert e.beta(*p) == pytest.approx(np.sum((u / e.semi_axes) ** 2) - 1.0, rel=1e-13)
    # grad beta against AutoDiffXd of beta itself
    x = InitializeAutoDiff(p).flatten()
    for shape in (s, e, DiscWorkspace((0.0, 0.0, 0.0), 3.0)):
        ad = shape.beta(*x)
        assert np.allclose(ad.derivatives(), shape.grad_beta(*p), rtol=1e-13)


@pytest.mark.slow
def test_the_ellipsoid_distance_is_exact_against_its_surface():
    """The signed distance equals the least distance to a dense sampling of the surface (outside and
    inside, near the axes too), and is 0 on it."""
    e = _ellipsoid()
    a, b, c = e.semi_axes
    th, ph = np.meshgrid(np.linspace(0, np.pi, 361), np.linspace(0, 2 * np.pi, 721), indexing="ij")
    body = np.stack([a * np.sin(th) * np.cos(ph), b * np.sin(th) * np.sin(ph), c * np.cos(th)], -1).reshape(-1, 3)
    surface = body @ e.rotation.T + e.center
    rng = np.random.default_rng(3)
    points = np.vstack([e.center + rng.normal(scale=0.5, size=(40, 3)),
                        e.center + rng.normal(scale=0.08, size=(20, 3)),  # inside, mostly
                        e.center + e.rotation @ np.array([0.1, 0.0, 0.0]),  # on a body axis, inside
                        e.center + e.rotation @ np.array([0.0, 0.0, 0.5])])  # on the minor axis, outside
    d = e.signed_distance(*points.T)
    brute = np.min(np.linalg.norm(points[:, None, :] - surface[None], axis=2), axis=1)
    inside = np.array([e.beta(*p) < 0 for p in points])
    assert inside.sum() > 10 and (~inside).sum() > 10
    assert np.abs(np.abs(d) - brute).max() < 5e-4  # the sampling's own spacing, about 8.7e-3 rad x 0.4 m
    assert np.all(np.abs(d) <= brute + 1e-12)  # never farther than a surface point
    assert np.all((d < 0) == inside)
    assert np.abs(e.signed_distance(*surface[::997].T)).max() < 1e-12


def test_rays_and_segments_meet_the_shapes_where_they_should():
    e, s = _ellipsoid(), DiscObstacle((0.0, 0.0, 1.0), 0.5)
    o = np.array([0.0, 0.0, 0.0])
    d = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    assert s.ray_distances(o, d) == pytest.approx([0.5, np.inf])
    toward = (np.array(e.center) - o) / np.linalg.norm(e.center)
    r = e.ray_distances(o, toward[None])[0]
    assert abs(e.beta(*(o + r * toward))) < 1e-12
    assert e.segments_meet(o[None], np.array(e.center)[None])[0]
    assert not e.segments_meet(o[None], -np.array(e.center)[None])[0]


# -- the navigation function in space --------------------------------------------------------------------


def test_phi_in_space_is_zero_at_the_source_one_on_the_boundary_and_its_gradient_is_exact():
    ws = DiscWorkspace((0.0, 0.0, 0.0), 3.0)
    m = ObstacleMap(ws, (DiscObstacle((-1.0, 0.0, 0.2), 0.25), _ellipsoid()), 3.0)
    f = SourceField((1.0, 2.0, 0.5), (0.1, -0.2, 0.3))
    assert phi_at(m, f, 0.1, -0.2, 0.3) == 0.0
    assert phi_at(m, f, 0.0, 0.0, 3.0) == pytest.approx(1.0, abs=1e-12)  # the wall
    assert phi_at(m, f, -1.0, 0.25, 0.2) == pytest.approx(1.0, abs=1e-12)  # the sphere's surface
    p = np.array([0.4, 0.6, -0.5])
    x = InitializeAutoDiff(p).flatten()
    f0 = sum(qi * (xi - si) ** 2 for qi, xi, si in zip(f.q, x, f.position))
    ad = f0 * (f0 ** 3 + m.beta(*x)) ** (-1.0 / 3.0)
    assert np.allclose(ad.derivatives(), grad_phi_at(m, f, *p), rtol=1e-10)
    with pytest.raises(ValueError, match="a point of 2 coordinates for a source in R\\^3"):
        phi_at(m, f, 0.1, 0.2)


def test_the_third_dither_axis_is_uncorrelated_with_the_pair_and_their_products():
    """Over the common period 4 pi / omega, each component is orthogonal to every other and to every
    product of two (the averaging's conditions)."""
    omega = 40.0
    t = np.linspace(0.0, 4 * np.pi / omega, 4001)[:-1]
    z = np.array([dither(omega, ti, n=3) for ti in t]).T
    assert THIRD_AXIS_RATIO == 1.5
    for i in range(3):
        for j in range(3):
            if i != j:
                assert abs(np.mean(z[i] * z[j])) < 1e-12
            for k in range(3):
                assert abs(np.mean(z[i] * z[j] * z[k])) < 1e-12


# -- the loop in space against an independent integration -----------------------------------------------


def _independent(duration: float):
    """The appendix system in (p_hat, eta), in space, written from the paper: the probe at
    p_hat + alpha z(t), z = (sin wt, -cos wt, sin 1.5 wt); phi = f0 / (f0^k + beta)^(1/k) with
    beta = (R^2 - |q|^2) prod_i beta_i; eta' = h (phi - eta), p_hat' = C z (phi - eta)."""
    om, al, C, h, k = 40.0, 0.07, -10.0, 20.0, 3.0
    spheres = [(np.array([-1.0, 0.0, 0.2]), 0.25), (np.array([-0.2, 1.2, -0.3]), 0.25)]
    cr, sr, cy, sy, = math.cos(math.radians(10)), math.sin(math.radians(10)), math.cos(math.radians(30)), \
        math.sin(math.radians(30))
    R = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]]) @ np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    A = R @ np.diag(1 / np.array([0.4, 0.25, 0.2]) ** 2) @ R.T
    ce = np.array([0.8, 1.1, 0.3])

    def phi(q):
        f0 = q @ q
        b = 9.0 - q @ q
        for c, r in spheres:
            b *= (q - c) @ (q - c) - r * r
        b *= (q - ce) @ A @ (q - ce) - 1.0
        return f0 / (f0 ** k + b) ** (1 / k)

    def z(t):
        return np.array([math.sin(om * t), -math.cos(om * t), math.sin(1.5 * om * t)])

    def rhs(t, s):
        e = phi(s[:3] + al * z(t)) - s[3]
        return np.r_[C * z(t) * e, h * e]

    p0 = np.array([0.6, 1.9, 0.5])
    return solve_ivp(rhs, (0.0, duration), np.r_[p0, phi(p0 + al * z(0.0))], method="DOP853", rtol=1e-12,
                     atol=1e-14, dense_output=True)


@pytest.mark.slow
def test_the_loop_in_space_agrees_with_an_independent_integration_to_1e6_over_60_s():
    sc = parse_scenario(WORLD, "space.yaml")
    import dataclasses

    tight = SimulatorConfig(integration_scheme="runge_kutta5", accuracy=1e-11, max_step_size=0.005)
    r = simulate(dataclasses.replace(sc, simulator=tight))
    assert r.summary["run"]["implementation"] == "fast" and r.q.shape[1] == 3
    ref = _independent(60.0)
    p = ref.sol(r.t)[:3].T
    assert np.linalg.norm(r.p_hat[-1] - r.p_hat[0]) > 0.5  # it moved, in all three axes
    assert np.all(np.abs(r.p_hat[-1] - r.p_hat[0]) > 0.05)
    assert np.abs(r.p_hat - p).max() < 1e-6
    assert r.summary["min_clearance_m"] > 0 and not r.summary["collided"]


@pytest.mark.slow
def test_the_modular_diagram_in_space_is_the_compiled_one():
    import dataclasses

    sc = dataclasses.replace(parse_scenario(WORLD, "space.yaml"), simulator=SimulatorConfig(
        integration_scheme="runge_kutta5", accuracy=1e-10, max_step_size=0.005))
    fast, modular = simulate(sc, 5.0), simulate(sc, 5.0, implementation="modular")
    assert fast.summary["run"]["implementation"] == "fast"
    assert np.abs(fast.p_hat - modular.p_hat).max() < 1e-6
    assert list(fast.columns())[:10] == ["t", "x", "y", "z", "px", "py", "pz", "phi", "e", "sx"]


def test_a_planar_shape_in_space_and_the_planar_variants_are_refused_in_one_line():
    with pytest.raises(ScenarioError, match=r"world.obstacles\[0\]: !Disc is a shape in the plane, the world is in "
                                            r"space: write !Sphere or !Ellipsoid"):
        parse_scenario(WORLD.replace("!Sphere {center: [-1.0, 0.0, 0.2]", "!Disc {center: [-1.0, 0.0, 0.2]"), "s.yaml")
    with pytest.raises(ScenarioError, match=r"start: expected 3 numbers \[x, y, z\], got 2"):
        parse_scenario(WORLD.replace("start: [0.6, 1.9, 0.5]", "start: [0.6, 1.9]"), "s.yaml")
    with pytest.raises(ScenarioError, match=r"robot: !Mecanum is a planar wheeled base"):
        parse_scenario(WORLD + "robot: !Mecanum {}\n", "s.yaml")
    with pytest.raises(ScenarioError, match=r"esc.loop: !Normalized is planar for now; in space the loop is "
                                            r"!Paper \{\} or !Sampled \{sample_ratio\}$"):
        parse_scenario(WORLD.replace("h: 20.0}", "h: 20.0, loop: !Normalized {}}"), "s.yaml")
    assert parse_scenario(WORLD.replace("h: 20.0}", "h: 20.0, loop: !Sampled {}}"), "s.yaml").esc.is_discrete


@pytest.mark.slow
def test_the_averaged_model_in_space_matches_drakes_linearize_and_the_floquet_exponents():
    """A = blockdiag(K [I + (h/omega) J], K_3) grad^2 phi(p*): Drake's Linearize of the AveragedModel is the
    closed form, and its eigenvalues are the true loop's Floquet exponents (period 4 pi / omega) to 2 %."""
    from navesc_drake.analysis.floquet import floquet_analysis
    from navesc_drake.analysis.linearization import linearize_averaged

    sc = parse_scenario(WORLD, "space.yaml")
    lin = linearize_averaged(sc)
    assert lin.A.shape == (3, 3) and lin.relative_error < 1e-12
    e = sc.esc
    w3 = 1.5 * e.omega
    K3 = e.C * e.alpha * w3**2 / (2 * (w3**2 + e.h**2))
    beta = sc.make_obstacle_map().beta(0.0, 0.0, 0.0)
    assert lin.A[2, 2] == pytest.approx(K3 * 2.0 * beta ** (-1 / 3), rel=1e-12)  # q_z = 1, k = 3
    fl = floquet_analysis(sc)
    assert fl.period == pytest.approx(4 * np.pi / e.omega) and fl.state_names == ["eta", "p_hat_x", "p_hat_y", "p_hat_z"]
    slow = np.sort_complex(fl.exponents[np.abs(fl.exponents) < 1.0])
    averaged = np.sort_complex(lin.eigenvalues)
    assert np.all(np.abs(slow - averaged) / np.abs(averaged) < 0.02)


@pytest.mark.slow
def test_the_averaged_model_in_space_follows_the_loop_side_by_side():
    from navesc_drake import simulate_side_by_side

    sc = parse_scenario(WORLD, "space.yaml")
    r = simulate_side_by_side(sc, 20.0)
    assert r.summary["run"]["implementation"] == "fast" and r.p_av.shape[1] == 3
    assert np.linalg.norm(r.p_av[-1] - r.p_av[0]) > 1.0  # it travels a metre, and stays within
    assert r.summary["averaged_model"]["max_deviation_m"] < sc.epsilon  # O(epsilon): 5.7 mm for epsilon 17.5 mm


@pytest.mark.slow
def test_the_averaging_error_in_space_is_order_epsilon():
    """sup |p_hat - p_av| over one averaged path against epsilon, in particle_spheres: slope 1 in omega
    (h/omega held) and in alpha (the window 10 s alpha_0 / alpha), each within 0.9-1.1."""
    from navesc_drake import load_scenario
    from navesc_drake.analysis.averaging_error import deviation_scaling

    out = deviation_scaling(load_scenario("particle_spheres"))
    for sweep in ("omega_sweep", "alpha_sweep"):
        assert 0.9 <= out[sweep]["slope"] <= 1.1, out[sweep]
        eps = [r["epsilon"] for r in out[sweep]["rows"]]
        assert max(eps) / min(eps) >= 8
    windows = [r["window_s"] for r in out["alpha_sweep"]["rows"]]
    assert windows == pytest.approx([40.0, 20.0, 10.0, 5.0])  # alpha 0.0175 ... 0.14 about alpha_0 = 0.07


def test_the_sampled_integrator_in_space_steps_as_its_equation():
    """p_hat[n+1] = p_hat[n] + T_s C z(omega t_n) e with the third axis at omega_3, for a constant e; the
    held command carries the reference from r[n] to r[n+1] = p_hat[n+1] + alpha z(omega t_{n+1})."""
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

    from navesc_drake.systems import DiscreteDemodulatorIntegrator

    omega, alpha, C, e, Ts, p0 = 40.0, 0.07, -10.0, 0.3, 2 * math.pi / 400, (0.5, -0.2, 1.0)
    builder = DiagramBuilder()
    src = builder.AddSystem(ConstantVectorSource([e]))
    esc = builder.AddSystem(DiscreteDemodulatorIntegrator(omega, alpha, C, Ts, p0))
    builder.Connect(src.get_output_port(), esc.GetInputPort("e"))
    sim = Simulator(builder.Build())
    ctx = esc.GetMyContextFromRoot(sim.get_mutable_context())
    steps = 25
    sim.AdvanceTo(steps * Ts - 1e-9)  # updates at t = 0, Ts, ..., (steps - 1) Ts
    tn = Ts * np.arange(steps)
    z = np.array([np.sin(omega * tn), -np.cos(omega * tn), np.sin(THIRD_AXIS_RATIO * omega * tn)])
    expected = np.array(p0) + Ts * C * e * z.sum(axis=1)
    assert np.abs(esc.GetOutputPort("p_hat").Eval(ctx) - expected).max() < 1e-14
    t_next = steps * Ts
    w = np.array([np.sin(omega * t_next), -np.cos(omega * t_next), np.sin(THIRD_AXIS_RATIO * omega * t_next)])
    sim.get_mutable_context().SetTime(t_next)  # the held command reaches the next sample's reference exactly
    assert np.abs(esc.GetOutputPort("reference").Eval(ctx) - (expected + alpha * w)).max() < 1e-12


@pytest.mark.slow
def test_the_sampled_loop_in_space_approaches_the_continuous_one_as_one_over_the_ratio():
    import dataclasses

    from navesc_drake.config.esc import Sampled

    sc = parse_scenario(WORLD, "space.yaml")
    cont = simulate(sc, duration=20.0)
    devs = []
    for ratio in (10, 20, 50, 100):
        r = simulate(dataclasses.replace(sc, esc=dataclasses.replace(sc.esc, loop=Sampled(float(ratio)))),
                     duration=20.0)
        assert r.summary["run"]["implementation"] == "fast" and r.p_hat.shape[1] == 3
        devs.append(np.abs(r.p_hat - cont.p_hat).max())
    assert all(a > b for a, b in zip(devs, devs[1:])), devs
    slope = np.polyfit(np.log([10, 20, 50, 100]), np.log(devs), 1)[0]  # forward-Euler sampling
    assert -1.2 < slope < -0.8, (slope, devs)


@pytest.mark.slow
def test_the_adaptive_k_finds_a_spurious_minimum_behind_a_sphere_and_the_k_that_removes_it():
    """A source elongated across an obstacle's axis (q = (1, 2.5, 2.5), a sphere of radius 0.5 at 0.9 m on
    x): for small k phi has a minimum behind the sphere, on its axis by symmetry; ``adaptive_k`` gives the
    smallest k without it. The minimum is checked on its own: phi there is below phi on a small sphere
    of directions around it."""
    from navesc_drake.model.k_policy import adaptive_k, local_minima

    ws, obs = DiscWorkspace((0.0, 0.0, 0.0), 3.0), (DiscObstacle((0.9, 0.0, 0.0), 0.5),)
    field = SourceField((1.0, 2.5, 2.5), (0.0, 0.0, 0.0))
    k = adaptive_k(ObstacleMap(ws, obs, 1.0), field, 1.0, k_above_obstacles=False)
    assert 2.0 <= k <= 8.0 and not local_minima(ObstacleMap(ws, obs, k), field)
    (m,) = local_minima(ObstacleMap(ws, obs, k - 1.0), field)
    m = np.array(m)
    assert m[0] > 1.4 and np.abs(m[1:]).max() < 1e-4  # behind the sphere, on its axis
    rng = np.random.default_rng(3)
    u = rng.normal(size=(200, 3))
    around = m + 1e-3 * u / np.linalg.norm(u, axis=1)[:, None]
    near = ObstacleMap(ws, obs, k - 1.0)
    assert np.all(phi_at(near, field, *around.T) > phi_at(near, field, *m))
    # and with k >= n + 1 asked for, never below 2 for one sphere
    assert adaptive_k(ObstacleMap(ws, obs, 1.0), field, 1.0) == k


def test_the_generator_draws_worlds_in_space_for_a_base_in_space_and_planar_ones_as_before():
    from navesc_drake import load_scenario
    from navesc_drake.config.random_worlds import RandomWorldConfig, random_world
    from navesc_drake.config.validation import validate

    cfg = RandomWorldConfig(obstacles=6, unknown=True)
    for seed in range(5):
        sc = validate(random_world(load_scenario("particle_spheres_unknown"), cfg, seed))
        centres = np.array([o.center for o in sc.world.obstacles])
        radii = np.array([o.radius for o in sc.world.obstacles])
        assert centres.shape == (6, 3) and not any(o.known for o in sc.world.obstacles)
        assert np.linalg.norm(sc.start) == pytest.approx(cfg.start_radius)
        assert np.all(np.abs(sc.source.position) <= cfg.source_half_width)
        assert np.all(np.linalg.norm(centres, axis=1) + radii <= cfg.workspace_radius - cfg.gap + 1e-12)
        gaps = np.linalg.norm(centres[:, None] - centres[None], axis=2) - radii[:, None] - radii[None]
        assert np.all(gaps[~np.eye(6, dtype=bool)] >= cfg.gap)
    planar = random_world(load_scenario("particle_unknown"), RandomWorldConfig(unknown=True), 3)
    assert [type(o).__name__ for o in planar.world.obstacles] == ["Disc"] * 5
    assert planar.world.obstacles[0].center == pytest.approx([-0.7377077405678087, 0.3295956123499258], abs=0)


@pytest.mark.slow
def test_the_adaptive_k_grows_the_map_order_in_space_and_reaches_the_source():
    import dataclasses

    from navesc_drake import load_scenario
    from navesc_drake.model.k_policy import Adaptive

    sc = load_scenario("particle_spheres_unknown")
    sc = dataclasses.replace(sc, navigation=dataclasses.replace(sc.navigation, k_policy=Adaptive()))
    r = simulate(sc)
    s = r.summary
    assert s["reached"] and not s["collided"] and s["map"]["discoveries"]
    n = len(s["map"]["discovered_obstacles"])
    assert s["map"]["k"] >= n + 1  # k >= n + 1 for the n spheres found (the +1 rule from 0 gives n)


@pytest.mark.slow
def test_the_replay_of_a_run_in_space_is_one_offline_page_with_the_scene(tmp_path):
    import base64
    import re

    from navesc_drake import load_scenario
    from navesc_drake.app.replay import replay_html

    r = simulate(load_scenario("particle_spheres_unknown"), 100.0)
    assert r.summary["map"]["discoveries"]
    html = replay_html(r, fps=5.0, trail_segments=20)
    assert not re.findall(r"<(?:script|link|img)[^>]+(?:src|href)\s*=\s*[\"']https?://", html, flags=re.I)
    commands = [base64.b64decode(c) for c in re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", html)]
    scene = b"".join(commands)
    for path in (b"/robot", b"/p_hat", b"/source", b"trail/segment_19", b"map/entry_0", b"world/wall", b"world/obstacle_4"):
        assert path in scene, path
    assert b"map/entry_1" not in scene  # one sphere discovered: one entry, drawn once


MINIMAL = """
world:
  workspace: {center: [0.0, 0.0, 0.0], radius: 3.0}
  obstacles:
    - !Sphere {center: [0.5, 1.0, 0.3], radius: 0.3}
    - !Ellipsoid {center: [-0.8, -0.5, 0.2], semi_axes: [0.4, 0.3, 0.2]}
source: {position: [0.0, 0.0, 0.0]}
start: [1.0, 1.8, 1.0]
"""


def test_a_file_giving_only_the_world_the_source_and_the_start_runs_in_space_with_the_defaults():
    sc = parse_scenario(MINIMAL, "minimal.yaml")
    assert sc.source.q == [1.0, 1.0, 1.0] and sc.dimension == 3
    given = MINIMAL.replace("source: {position: [0.0, 0.0, 0.0]}", "source: {position: [0.0, 0.0, 0.0], q: [2.0, 1.0, 0.5]}")
    assert parse_scenario(given, "m.yaml").source.q == [2.0, 1.0, 0.5]  # a file's own q stays


@pytest.mark.slow
def test_the_defaults_reach_the_source_in_space():
    r = simulate(parse_scenario(MINIMAL, "minimal.yaml"))
    assert r.summary["reached"] and not r.summary["collided"] and r.summary["min_clearance_m"] > 0.1


@pytest.mark.slow
def test_the_floquet_analysis_of_the_sampled_loop_in_space_holds_its_memory_in_three_axes():
    """The sampled integrator's memory in space (p_hat, v, r: three each, and t_n) is named and made
    consistent with p_hat; the orbit is found and the exponents are the filter's -h and three ESC modes."""
    import dataclasses

    from navesc_drake import load_scenario
    from navesc_drake.analysis.floquet import floquet_analysis
    from navesc_drake.config.esc import Sampled

    sc = load_scenario("particle_spheres")
    sc = dataclasses.replace(sc, esc=dataclasses.replace(sc.esc, loop=Sampled(10.0)))
    fa = floquet_analysis(sc)
    assert fa.state_names == ["eta", "p_hat_x", "p_hat_y", "p_hat_z"]  # the loop's own state
    exps = np.sort_complex(np.asarray(fa.exponents, dtype=complex))
    assert len(exps) == 4 and abs(exps[0].real + sc.esc.h) < 0.05 * sc.esc.h
    assert np.all(exps.real < 0) and np.all(np.abs(exps[1:].real) < 1.0)
