"""The range scanner in space (``model.lidar`` and ``model.lidar_map`` with n = 3): its rays against the
closed-form intersections, the Fibonacci sphere's cover of the directions, the sphere fit (exact without
noise, within its standard errors with it), two spheres side by side mapped as two, the ball map slots,
the YAML, and the bundled ``particle_spheres_lidar`` on both paths.

The closed forms here are written from the geometry (a ray o + t u meets |p - c| = r at
t = -b - sqrt(b^2 - |o - c|^2 + r^2), b = u . (o - c); an ellipsoid is the unit sphere in its body frame
scaled by its semi-axes), not read from the package.
"""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.symbolic import Variable
from pydrake.systems.analysis import SimulatorConfig

from navesc_drake import load_scenario, parse_scenario, simulate
from navesc_drake.analysis.map_accuracy import entry_match, map_accuracy
from navesc_drake.errors import ScenarioError
from navesc_drake.model import lidar
from navesc_drake.model.detection import Lidar
from navesc_drake.model.disc import DiscObstacle, DiscWorkspace
from navesc_drake.model.ellipsoid import EllipsoidObstacle
from navesc_drake.model.k_policy import Fixed
from navesc_drake.model.lidar_map import LidarMapRule
from navesc_drake.model.navigation import ObstacleMap
from navesc_drake.model.online_map import OnlineMap
from navesc_drake.model.source_field import SourceField
from navesc_drake.model.world import World
from navesc_drake.wiring.map_slots import map_parameters, symbolic_map

BEAMS = 2000  # the bundled scenario's


def _sphere_entry(o, u, c, r):
    """The ray's range to the sphere (inf if it misses): the nearer root of |o + t u - c|^2 = r^2."""
    w = np.asarray(o) - c
    b = u @ w
    disc = b * b - (w @ w - r * r)
    if disc < 0:
        return math.inf
    t = -b - math.sqrt(disc)
    return t if t > 1e-12 else math.inf


def test_a_ray_returns_the_closed_form_range_of_spheres_ellipsoids_and_the_wall():
    ball = DiscObstacle((0.5, 0.2, -0.1), 0.3, known=False)
    ell = EllipsoidObstacle((-0.9, 0.4, 0.5), (0.4, 0.25, 0.15), (0.3, -0.2, 0.9), known=False)
    world = World(DiscWorkspace((0.0, 0.0, 0.0), 3.0), (ball, ell))
    o = np.array([-0.2, -0.1, 0.15])
    s = lidar.cast(world, o, 500, max_range=1.2)
    R, axes = ell.rotation, np.asarray(ell.semi_axes)
    n_ball = n_ell = 0
    for u, measured, hit in zip(s.directions, s.ranges, s.obstacle):
        t_ball = _sphere_entry(o, u, np.asarray(ball.center), ball.radius)
        # the ellipsoid: in body coordinates scaled by the semi-axes it is the unit sphere, and a ray
        # o' + t u' with u' not unit meets it at the nearer root of |o' + t u'|^2 = 1
        ob, ub = (R.T @ (o - ell.center)) / axes, (R.T @ u) / axes
        a, b, c = ub @ ub, ub @ ob, ob @ ob - 1.0
        disc = b * b - a * c
        t_ell = (-b - math.sqrt(disc)) / a if disc >= 0 and (-b - math.sqrt(disc)) > 0 else math.inf
        t_wall = -(u @ o) + math.sqrt((u @ o) ** 2 - (o @ o - 9.0))
        expected = min(t_ball, t_ell, t_wall)
        assert measured == pytest.approx(expected, abs=1e-12)
        assert hit == (min(t_ball, t_ell) < t_wall and expected <= 1.2)
        n_ball += hit and t_ball < t_ell
        n_ell += hit and t_ell < t_ball
    assert n_ball > 10 and n_ell > 5  # both shapes seen by many beams


def test_the_fibonacci_directions_cover_the_sphere():
    """Every direction of space lies within 1.4 times the least covering angle any B directions can have
    (B caps of angle theta cover the sphere only if B 2 pi (1 - cos theta) >= 4 pi); the exact covering
    angle (Voronoi vertices) bounds a dense random sample of directions, and is attained nearly by it."""
    rng = np.random.default_rng(3)
    probe = rng.normal(size=(20000, 3))
    probe /= np.linalg.norm(probe, axis=1)[:, None]
    for beams in (200, 2000):
        d = lidar.sphere_directions(beams)
        assert d.shape == (beams, 3) and np.allclose(np.linalg.norm(d, axis=1), 1.0, atol=1e-15)
        cover = lidar.covering_angle(beams)
        lower = math.acos(1.0 - 2.0 / beams)
        assert lower < cover <= 1.4 * lower
        nearest = np.arccos(np.clip((probe @ d.T).max(axis=1), -1.0, 1.0))
        assert nearest.max() <= cover + 1e-12
        assert nearest.max() >= 0.85 * cover
        assert abs(d.mean(axis=0)).max() < 2.0 / beams  # no side favoured
    edges, angles = lidar.beam_graph(BEAMS)
    # the triangulation of the sphere: E = 3 B - 6 edges (Euler), and every beam has a neighbour
    assert len(edges) == 3 * BEAMS - 6 and len(np.unique(edges)) == BEAMS
    # a triangle's vertices lie within the covering angle of its circumcentre: no edge is longer than twice it
    assert angles.max() <= 2.0 * lidar.covering_angle(BEAMS) + 1e-12


def _cap(centre, radius, origin, noise=0.0, seed=0):
    """A scan of one sphere from ``origin``: (the hits, the scan, the beams' directions of the hits)."""
    world = World(DiscWorkspace((0.0, 0.0, 0.0), 3.0), (DiscObstacle(centre, radius, known=False),))
    s = lidar.cast(world, origin, BEAMS, 1.5, noise, np.random.default_rng(seed))
    return s.points, s, s.directions[s.hit_beams]


def test_a_sphere_fit_from_noise_free_hits_is_the_sphere_to_1e_9():
    centre, radius = np.array([0.3, -0.2, 0.1]), 0.25
    pts, s, _ = _cap(centre, radius, centre + [0.55, 0.3, -0.2])
    assert 30 < len(pts) < BEAMS / 2  # one side only
    c, r = lidar.fit_sphere(pts)
    assert np.abs(np.subtract(c, centre)).max() < 1e-9 and abs(r - radius) < 1e-9
    rule = LidarMapRule(BEAMS, 1.5, dimension=3)
    fit, se = rule.accept(pts, np.broadcast_to(s.origin, pts.shape), s)
    assert isinstance(fit, DiscObstacle) and fit.dimension == 3
    assert np.abs(np.subtract(fit.center, centre)).max() < 1e-9 and abs(fit.radius - radius) < 1e-9
    assert se < 1e-6  # noise-free: the boundary is known to the noise floor


def test_with_range_noise_the_fit_errs_by_its_standard_errors():
    """sigma = 5 mm along each beam, 60 scans of one cap: the refined fit's error e in (c, r), in the
    metric of its covariance S = sigma^2 (J^T J)^-1 J^T W J (J^T J)^-1 (J = d(|p - c| - r)/d(c, r) at the true
    sphere, rows (-n_i, -1); W = diag((u_i . n_i)^2), a range error along the beam u_i moving the hit by
    its normal component), is chi^2 with 4 degrees of freedom: mean 4 (its mean over 60 within 3 standard
    deviations, sqrt(8 / 60)), and no coordinate off by 4.5 of its standard errors."""
    centre, radius, sigma = np.array([0.3, -0.2, 0.1]), 0.25, 0.005
    origin = centre + [0.55, 0.3, -0.2]
    clean, _, u = _cap(centre, radius, origin)
    n = (clean - centre) / radius
    J = np.column_stack([-n, -np.ones(len(n))])
    W = np.einsum("ij,ij->i", u, n) ** 2
    inv = np.linalg.inv(J.T @ J)
    S = sigma**2 * inv @ (J.T * W) @ J @ inv
    se = np.sqrt(np.diag(S))
    stats, worst = [], 0.0
    for seed in range(60):
        pts, _, _ = _cap(centre, radius, origin, sigma, seed)
        fit = lidar.refine(DiscObstacle(*lidar.fit_sphere(pts)), pts)
        e = np.r_[np.subtract(fit.center, centre), fit.radius - radius]
        stats.append(e @ np.linalg.solve(S, e))
        worst = max(worst, np.abs(e / se).max())
    assert abs(np.mean(stats) - 4.0) <= 3.0 * math.sqrt(8.0 / 60)
    assert worst < 4.5
    assert 1e-4 < se.max() < 0.05  # a real uncertainty, well below the sphere's size


def _tour(world, radius, heights=(-0.3, 0.0, 0.3), per=10):
    """Poses around the origin on circles of ``radius`` at a few heights, those in free space."""
    out = []
    for z in heights:
        for th in np.linspace(0.0, 2.0 * np.pi, per, endpoint=False):
            q = np.array([radius * math.cos(th), radius * math.sin(th), z])
            if world.clearance(*q) > 0.05:
                out.append(q)
    return out


@pytest.mark.parametrize("gap, noise", [(0.03, 0.0), (0.05, 0.005), (0.15, 0.0)])
def test_two_spheres_side_by_side_are_not_merged(gap, noise):
    """Two spheres of 0.25 m, 3 to 15 cm apart, toured from every side: two map entries, each on its own
    sphere (to 1e-6 m noise-free; within 1 cm at sigma = 5 mm)."""
    a = DiscObstacle((-0.25 - gap / 2, 0.0, 0.0), 0.25, known=False)
    b = DiscObstacle((0.25 + gap / 2, 0.05, 0.0), 0.25, known=False)
    world = World(DiscWorkspace((0.0, 0.0, 0.0), 3.0), (a, b))
    detection = Lidar(beams=BEAMS, max_range=1.5, noise_std=noise, min_hits=8, fit="circle")
    rules = OnlineMap(world, ObstacleMap(world.workspace, (), 1.0), SourceField((1.0, 1.0, 1.0), (0.0, 0.0, 0.0)),
                      detection, Fixed(), 0.05)
    s = rules.initial()
    for n, q in enumerate(_tour(world, 0.9)):
        s = rules.scan(s, n / detection.rate, q, 1.0)
    acc = map_accuracy(world, s.map, 0, 0.05)
    assert acc == {"entries": 2, "obstacles": 2, "matched": 2, "duplicates": 0, "phantoms": 0}
    tol = 1e-6 if noise == 0 else 0.01
    for entry in s.map.obstacles:
        fit = entry.inflated(-0.05)
        true = world.obstacles[entry_match(fit, world.obstacles)]
        assert math.dist(fit.center, true.center) < tol and abs(fit.radius - true.radius) < tol
    assert len(s.clusters) == 2


def test_a_ball_slot_is_the_spheres_beta_and_an_empty_one_is_one():
    """The compiled map in space: [k, offset, (c, r^2, s) per slot]; beta of the symbolic map at the
    parameters of a map of two spheres equals the map's own beta, and an inactive slot contributes 1."""
    ws = DiscWorkspace((0.0, 0.0, 0.0), 3.0)
    initial = ObstacleMap(ws, (DiscObstacle((1.0, 1.0, 1.0), 0.2),), 2.0)
    spheres = (DiscObstacle((-0.5, 0.2, 0.1), 0.3), DiscObstacle((0.4, -0.8, 0.3), 0.25))
    full = dataclasses.replace(initial, obstacles=initial.obstacles + spheres, k=3.0, offset=0.1)
    sym, p = symbolic_map(initial, 3)
    values = map_parameters(full, 1, 3)
    assert len(values) == 2 + 5 * 3 and list(values[2:7]) == [-0.5, 0.2, 0.1, 0.09, 1.0]
    x = [Variable(n) for n in "xyz"]
    beta = sym.beta(*x)
    for point in ([0.3, 0.4, -0.2], [-1.2, 0.9, 0.6], [0.0, -0.1, 0.05]):
        env = {**{v: float(a) for v, a in zip(p, values)}, **dict(zip(x, point))}
        assert beta.Evaluate(env) == pytest.approx(full.beta(*point), rel=1e-13)
        assert sym.k.Evaluate(env) == 3.0


SPACE_LIDAR = """
name: space_lidar
world:
  workspace: {center: [0.0, 0.0, 0.0], radius: 3.0}
  obstacles:
    - !Sphere {center: [-1.0, 0.0, 0.2], radius: 0.25, known: false}
    - !Ellipsoid {center: [0.8, 1.1, 0.3], semi_axes: [0.4, 0.25, 0.2], known: true}
source: {position: [0.0, 0.0, 0.0], q: [1.0, 1.0, 1.0]}
esc: {omega: 40.0, alpha: 0.07, C: -10.0, h: 20.0}
navigation: {k: 1.0, k_policy: !Increment {}, inflation: 0.05}
detection: !Lidar {beams: 1000, max_range: 1.5}
start: [0.6, 1.9, 0.5]
duration: 60.0
"""


def test_the_lidar_in_space_is_read_from_yaml_and_bad_values_are_one_line():
    sc = parse_scenario(SPACE_LIDAR, "s.yaml")
    assert sc.detection.beams == 1000 and sc.dimension == 3
    rules = OnlineMap(sc.make_world(), sc.make_obstacle_map(), sc.make_source_field(), sc.detection)
    assert rules.lidar_rule.dimension == 3
    with pytest.raises(ScenarioError, match=r"detection.fit: in space the lidar's fits are spheres"):
        parse_scenario(SPACE_LIDAR.replace("max_range: 1.5}", "max_range: 1.5, fit: ellipse}"), "s.yaml")
    with pytest.raises(ScenarioError, match=r"world.obstacles\[1\]: the lidar in space maps spheres only"):
        parse_scenario(SPACE_LIDAR.replace("known: true", "known: false"), "s.yaml")
    with pytest.raises(ScenarioError, match=r"detection.beams: must be positive"):
        parse_scenario(SPACE_LIDAR.replace("beams: 1000", "beams: 0"), "s.yaml")
    with pytest.raises(ScenarioError, match=r"detection.noise_std"):
        parse_scenario(SPACE_LIDAR.replace("max_range: 1.5}", "max_range: 1.5, noise_std: -0.1}"), "s.yaml")


@pytest.mark.slow
def test_the_bundled_3d_lidar_run_maps_every_sphere_and_reaches_the_source():
    """particle_spheres_lidar, 120 s: five entries for the five spheres, each the true sphere (inflated by
    5 cm) to 1e-9 m, k = 5 by the +1 rule; the source reached with no collision."""
    sc = load_scenario("particle_spheres_lidar")
    r = simulate(sc)
    world = sc.make_world()
    assert r.summary["run"]["implementation"] == "fast"
    assert r.summary["reached"] and not r.summary["collided"] and r.summary["min_clearance_m"] > 0.3
    assert map_accuracy(world, r.final_map, 0, 0.05) == {"entries": 5, "obstacles": 5, "matched": 5,
                                                          "duplicates": 0, "phantoms": 0}
    for entry in r.final_map.obstacles:
        fit = entry.inflated(-0.05)
        true = world.obstacles[entry_match(fit, world.obstacles)]
        assert math.dist(fit.center, true.center) < 1e-9 and abs(fit.radius - true.radius) < 1e-9
    assert r.summary["map"]["k"] == 5.0


@pytest.mark.slow
def test_the_3d_lidar_run_is_the_same_on_the_fast_and_the_modular_path():
    """The first 25 s of particle_spheres_lidar (all five discoveries) at a tight tolerance: the same map
    updates at the same times, and p_hat within 1e-6 m on the two paths."""
    tight = SimulatorConfig(integration_scheme="runge_kutta5", accuracy=1e-11, max_step_size=0.005)
    sc = dataclasses.replace(load_scenario("particle_spheres_lidar"), simulator=tight)
    fast, modular = simulate(sc, 25.0), simulate(sc, 25.0, implementation="modular")
    assert fast.summary["run"]["implementation"] == "fast" and modular.summary["run"]["implementation"] == "modular"
    a, b = fast.summary["map"]["discoveries"], modular.summary["map"]["discoveries"]
    assert len(a) == 5 and [(d["event"], d["obstacle"]) for d in a] == [(d["event"], d["obstacle"]) for d in b]
    assert all(abs(da["time_s"] - db["time_s"]) < 1e-6 for da, db in zip(a, b))
    assert np.abs(fast.p_hat - modular.p_hat).max() < 1e-6


def test_the_hull_tests_shortcuts_are_exact():
    """The hull test in space tries a beam on 32 facets first, and skips a hit's own beam that arrives at
    its hull vertex from outside a facet there: on the hull of two spheres' hits, the answers are those of
    every facet for every beam, and a beam with a point (of 400 along it) inside the shrunk hull enters it."""
    from scipy.spatial import ConvexHull

    from navesc_drake.model.lidar_map import _cyrus_beck, _enter_hull, _through_hull

    rng = np.random.default_rng(1)
    a, b = DiscObstacle((-0.3, 0.0, 0.0), 0.25, known=False), DiscObstacle((0.3, 0.1, 0.0), 0.25, known=False)
    world = World(DiscWorkspace((0.0, 0.0, 0.0), 3.0), (a, b))
    origins, points = [], []
    for q in ([0.0, -0.9, 0.2], [0.0, 0.9, -0.1], [0.9, 0.2, 0.3]):
        s = lidar.cast(world, q, BEAMS, 1.5)
        points.append(s.points)
        origins.append(np.broadcast_to(s.origin, s.points.shape))
    points, origins = np.vstack(points), np.vstack(origins)
    hull, erosion = ConvexHull(points), 0.01
    normals, offsets = hull.equations[:, :-1], -hull.equations[:, -1] - erosion
    starts = np.vstack([origins, rng.uniform(-1.0, 1.0, (3000, 3))])
    ends = np.vstack([points, rng.uniform(-1.0, 1.0, (3000, 3))])
    full = _cyrus_beck(normals, offsets, starts, ends)
    assert np.array_equal(_enter_hull(hull, erosion, starts, ends), full)
    assert 0 < full.sum() < len(full)
    t = np.linspace(0.0, 1.0, 400)
    inside = np.array([np.any(np.all((s + t[:, None] * (e - s)) @ normals.T <= offsets, axis=1))
                       for s, e in zip(starts, ends)])
    assert not np.any(inside & ~full)
    own = _through_hull(hull, origins, points)
    assert full[: len(points)].any() and not np.any(full[: len(points)] & ~own)  # no own beam that enters is skipped
    assert own.sum() < 0.5 * len(points)  # and most are
