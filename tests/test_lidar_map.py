"""The lidar's map (``model.lidar_map``): one entry per obstacle, phantom fits refused, on every path.

Each test states the physics it holds: the bundled ellipse world mapped as five entries, each on its own
obstacle; range noise and ``min_hits: 1`` giving no phantom and no duplicate; two obstacles closer than
the clustering distances mapped as two; random worlds of discs and ellipses; and the rule's parts (what
a fit must show to be accepted, what counts as a hit seen again).
"""

import dataclasses
import functools
import math
import types

import numpy as np
import pytest

from navesc_drake import load_scenario, simulate
from navesc_drake.analysis.map_accuracy import entry_match, map_accuracy
from navesc_drake.model.detection import Lidar
from navesc_drake.model.disc import DiscObstacle, DiscWorkspace
from navesc_drake.model.ellipse import EllipseObstacle
from navesc_drake.model.k_policy import Fixed
from navesc_drake.model.lidar import Scan, cast
from navesc_drake.model.lidar_map import HitClusters, LidarMapRule
from navesc_drake.model.navigation import ObstacleMap
from navesc_drake.model.online_map import OnlineMap
from navesc_drake.model.source_field import SourceField
from navesc_drake.model.world import World

INFLATION = 0.05  # the bundled lidar scenarios' guard, and the tours' below


def _size(shape) -> float:
    return 0.5 * (shape.bounding_radius + shape.inradius)


def _assert_one_entry_per_obstacle(world, obstacle_map, centre_tol, size_tol, inflation=INFLATION):
    """Every unknown obstacle has exactly one entry, every entry is on its own obstacle (no phantom, no
    duplicate), and each entry's centre and mean semi-axis are within the tolerances of its obstacle's
    (a tolerance below 1 is relative to the obstacle's mean semi-axis, else in metres)."""
    acc = map_accuracy(world, obstacle_map, 0, inflation)
    assert acc["phantoms"] == 0 and acc["duplicates"] == 0, acc
    assert acc["entries"] == acc["matched"] == acc["obstacles"] == len(world.obstacles), acc
    for entry in obstacle_map.obstacles:
        fit = entry.inflated(-inflation)
        true = world.obstacles[entry_match(fit, world.obstacles)]
        assert math.dist(fit.center, true.center) <= centre_tol * _size(true), (fit.describe(), true.describe())
        assert abs(_size(fit) - _size(true)) <= size_tol * _size(true), (fit.describe(), true.describe())


@functools.lru_cache(maxsize=None)
def _ellipse_world_run(noise: float = 0.0, min_hits: int = 8):
    sc = load_scenario("particle_lidar_ellipses")
    sc.detection = dataclasses.replace(sc.detection, noise_std=noise, min_hits=min_hits)
    return sc, simulate(sc)


@pytest.mark.slow
def test_the_ellipse_world_maps_five_obstacles_once_each():
    """particle_lidar_ellipses, 150 s, noise-free: five entries for the five obstacles, each the true
    ellipse (inflated) to 1e-6 m, and k = n + 1 = 6 for the adaptive policy (two fits of obstacle 0 from
    one scan made six entries and k = 7). The map never held two entries for one obstacle."""
    sc, r = _ellipse_world_run()
    world = sc.make_world()
    _assert_one_entry_per_obstacle(world, r.final_map, 1e-6, 1e-6)
    for entry in r.final_map.obstacles:
        fit = entry.inflated(-INFLATION)
        true = world.obstacles[entry_match(fit, world.obstacles)]
        assert isinstance(fit, EllipseObstacle)
        assert np.abs(true.signed_distance(*fit.outline(90).T)).max() < 1e-6  # the same ellipse
    assert r.summary["map"]["k"] == 6.0 and sorted(r.summary["map"]["discovered_obstacles"]) == [0, 1, 2, 3, 4]
    assert all(map_accuracy(world, m, 0, INFLATION)["duplicates"] == 0 for m in r.map_state.history)
    assert r.summary["reached"] and not r.summary["collided"]


@pytest.mark.slow
@pytest.mark.parametrize("noise", [0.005, 0.01, 0.02])
def test_range_noise_gives_no_phantom_and_no_duplicate(noise):
    """The ellipse world with range noise of 5 mm to 2 cm (up to 13 % of the thinnest semi-axis): still
    one entry per obstacle at the end, and the robot reaches the source without a collision. An ellipse
    the hits determine is fitted within a few cm (measured: centre 7 cm at most); one seen from one side
    only is a circle until its ellipse is determined, a stand-in centred inside it (measured: centre off by
    at most 0.69 and size by 0.43 of the mean semi-axis; bounds 0.75 and 0.5)."""
    sc, r = _ellipse_world_run(noise)
    world = sc.make_world()
    _assert_one_entry_per_obstacle(world, r.final_map, 0.75, 0.5)
    for entry in r.final_map.obstacles:
        fit = entry.inflated(-INFLATION)
        if isinstance(fit, EllipseObstacle):
            true = world.obstacles[entry_match(fit, world.obstacles)]
            assert math.dist(fit.center, true.center) <= 0.3 * _size(true)
    assert r.summary["reached"] and not r.summary["collided"]


@pytest.mark.slow
@pytest.mark.parametrize("noise", [0.0, 0.01])
def test_min_hits_one_gives_no_phantom_and_no_duplicate(noise):
    """min_hits: 1 (a fit from any cluster): a fit still needs one hit more than its parameters and must
    pass the residual, uncertainty and free-space tests, so the map ends with one entry per obstacle
    (noise-free: exact). Along the run the map never holds more than one entry too many (noise-free: never
    a phantom or a duplicate, and k = n + 1 = 6; with 1 cm of noise a duplicate for 0.3 s, merged), where
    fits of one or two hits made up to 29 entries and k = 30."""
    sc, r = _ellipse_world_run(noise, 1)
    world = sc.make_world()
    _assert_one_entry_per_obstacle(world, r.final_map, 1e-6 if noise == 0 else 0.75, 1e-6 if noise == 0 else 0.5)
    assert r.summary["reached"] and not r.summary["collided"]
    history = [map_accuracy(world, m, 0, INFLATION) for m in r.map_state.history]
    assert max(h["entries"] for h in history) <= len(world.obstacles) + 1
    assert r.summary["map"]["k"] <= len(world.obstacles) + 2
    if noise == 0:
        assert all(h["phantoms"] == h["duplicates"] == 0 for h in history) and r.summary["map"]["k"] == 6.0


@pytest.mark.slow
def test_the_modular_detector_and_the_fast_runner_build_the_same_map():
    """The ObstacleDetector (modular path) and the event runner (fast path) apply the same rule: over the
    first 15 s of the ellipse world (which hold the scan that used to split obstacle 0) the same map
    updates at the same times and the same entries."""
    sc = load_scenario("particle_lidar_ellipses")
    fast = simulate(sc, duration=15.0)
    modular = simulate(sc, duration=15.0, implementation="modular")
    assert modular.summary["run"]["implementation"] == "modular" and fast.summary["run"]["implementation"] == "fast"
    a, b = fast.summary["map"]["discoveries"], modular.summary["map"]["discoveries"]
    assert [(d["event"], d["obstacle"], d["k_after"]) for d in a] == [(d["event"], d["obstacle"], d["k_after"]) for d in b]
    assert all(abs(da["time_s"] - db["time_s"]) < 1e-6 for da, db in zip(a, b))
    assert len(fast.final_map.obstacles) == len(modular.final_map.obstacles) >= 2
    for x, y in zip(fast.final_map.obstacles, modular.final_map.obstacles):
        assert x.same_as(y, 1e-6)


# ---- scripted tours: the rule on worlds no scenario has -------------------------------------------------


def _tour(world, standoff: float = 0.35, per: int = 24):
    """Poses on a circle about each obstacle, those in free space."""
    path = []
    for o in world.obstacles:
        for th in np.linspace(0.0, 2.0 * np.pi, per, endpoint=False):
            q = np.asarray(o.center) + (o.bounding_radius + standoff) * np.array([np.cos(th), np.sin(th)])
            if world.clearance(*q) > 0.05:
                path.append(q)
    return path


def _map_along(world, path, detection):
    """The OnlineMap's state after a scan from each pose of ``path`` (k fixed: the rule alone)."""
    rules = OnlineMap(world, ObstacleMap(world.workspace, (), 1.0), SourceField((1.0, 1.0), (0.0, 0.0)),
                      detection, Fixed(), INFLATION)
    s = rules.initial()
    for n, q in enumerate(path):
        s = rules.scan(s, n / detection.rate, q, 1.0)
    return s


def _pair(kind: str, gap: float) -> World:
    if kind == "discs":
        shapes = (DiscObstacle((-0.25 - gap / 2, 0.0), 0.25, known=False), DiscObstacle((0.25 + gap / 2, 0.0), 0.25, known=False))
    elif kind == "ellipses":  # tip to tip
        shapes = (EllipseObstacle((-0.35 - gap / 2, 0.0), (0.35, 0.15), 0.0, known=False),
                  EllipseObstacle((0.35 + gap / 2, 0.0), (0.35, 0.15), 0.0, known=False))
    else:
        shapes = (DiscObstacle((-0.2 - gap / 2, 0.0), 0.2, known=False),
                  EllipseObstacle((0.3 + gap / 2, 0.0), (0.3, 0.12), 0.0, known=False))
    return World(DiscWorkspace((0.0, 0.0), 3.0), shapes)


@pytest.mark.parametrize("noise", [0.0, 0.005])
@pytest.mark.parametrize("gap", [0.01, 0.05])
@pytest.mark.parametrize("kind", ["discs", "ellipses", "disc and ellipse"])
def test_close_obstacles_map_as_two(kind, gap, noise):
    """Two obstacles 1 cm or 5 cm apart, closer than both clustering distances (the reach between clusters
    and the breakpoint within a scan), seen from a path around them both: two entries, one on each."""
    world = _pair(kind, gap)
    detection = Lidar(beams=180, max_range=1.5, noise_std=noise, min_hits=8, fit="auto")
    rule = LidarMapRule.of(detection)
    assert 0 < gap < rule.reach < rule.breakpoint(1.5)
    path = [np.array([1.2 * np.cos(t), 0.8 * np.sin(t)]) for t in np.linspace(0, 4 * np.pi, 120)]
    s = _map_along(world, path, detection)
    _assert_one_entry_per_obstacle(world, s.map, 1e-6 if noise == 0 else 0.1, 1e-6 if noise == 0 else 0.1)


def _random_world(seed: int, n: int = 5) -> World:
    """n discs and ellipses (semi-axes 0.08 to 0.45 m, aspect up to 3, any rotation) with gaps of 3 to
    30 cm between them, in a disc of radius 3 m."""
    rng = np.random.default_rng(seed)
    shapes = []
    while len(shapes) < n:
        a = rng.uniform(0.08, 0.45)
        if rng.uniform() < 0.5:
            shape = EllipseObstacle((0.0, 0.0), (a, max(a / rng.uniform(1.2, 3.0), 0.05)), rng.uniform(0, np.pi), known=False)
        else:
            shape = DiscObstacle((0.0, 0.0), a, known=False)
        rho, th = (2.4 - a) * math.sqrt(rng.uniform()), rng.uniform(0, 2 * np.pi)
        shape = dataclasses.replace(shape, center=(rho * math.cos(th), rho * math.sin(th)))
        gap, pts = rng.uniform(0.03, 0.3), shape.outline(200)
        if all(np.min(o.signed_distance(*pts.T)) >= gap for o in shapes):
            shapes.append(shape)
    return World(DiscWorkspace((0.0, 0.0), 3.0), tuple(shapes))


@pytest.mark.parametrize("noise", [0.0, 0.01])
@pytest.mark.parametrize("seed", range(6))
def test_random_worlds_of_discs_and_ellipses_map_each_obstacle_once(seed, noise):
    """Random worlds (seeded) toured at 0.35 m from every obstacle, fit auto: one entry per obstacle,
    noise-free exact, with 1 cm of range noise within 15 % of each obstacle's size."""
    world = _random_world(seed)
    s = _map_along(world, _tour(world), Lidar(beams=180, max_range=1.5, noise_std=noise, min_hits=8, fit="auto"))
    _assert_one_entry_per_obstacle(world, s.map, 1e-6 if noise == 0 else 0.15, 1e-6 if noise == 0 else 0.15)


# ---- the rule's parts ----------------------------------------------------------------------------------


def _still(origin, noise: float = 0.0) -> Scan:
    """A scan from ``origin`` with no free beam (the hits' own beams are the only evidence)."""
    return Scan(np.asarray(origin, dtype=float), np.zeros((0, 2)), np.zeros(0), np.zeros(0, dtype=bool), 1.5, noise)


def _arc(center, radius, start_deg, end_deg, n, noise=0.0, seed=0):
    th = np.radians(np.linspace(start_deg, end_deg, n))
    r = radius + np.random.default_rng(seed).normal(0.0, noise, n) if noise else radius
    return np.column_stack([center[0] + r * np.cos(th), center[1] + r * np.sin(th)])


def test_a_fit_needs_hits_that_contradict_it_and_determine_it():
    """What accepting a fit asks: noise-free, 4 hits on a disc give its circle exactly, 3 give nothing
    (no hit left to contradict a circle); 8 hits on a 6-degree arc with 1 cm of noise give nothing (circles
    of any radius fit them), the same 8 hits on a 100-degree arc give the disc."""
    rule = LidarMapRule(180, 1.5, 0.0, min_hits=1, fit="circle")
    origin = (1.0, 0.0)
    four = _arc((0.0, 0.0), 0.25, -30, 30, 4)
    fit, _ = rule.accept(four, np.broadcast_to(origin, four.shape), _still(origin))
    assert math.dist(fit.center, (0.0, 0.0)) < 1e-9 and abs(fit.radius - 0.25) < 1e-9
    assert rule.accept(four[:3], np.broadcast_to(origin, (3, 2)), _still(origin)) is None
    noisy = LidarMapRule(180, 1.5, 0.01, min_hits=1, fit="circle")
    short = _arc((0.0, 0.0), 0.25, -3, 3, 8, noise=0.01)
    assert noisy.accept(short, np.broadcast_to(origin, short.shape), _still(origin, 0.01)) is None
    wide = _arc((0.0, 0.0), 0.25, -50, 50, 8, noise=0.01)
    fit, se = noisy.accept(wide, np.broadcast_to(origin, wide.shape), _still(origin, 0.01))
    assert math.dist(fit.center, (0.0, 0.0)) < 0.03 and abs(fit.radius - 0.25) < 0.03 and se < 0.25 * 0.25


def test_a_fit_on_the_wrong_side_of_its_hits_or_across_free_space_is_refused():
    """A fit must leave the observed free space free: hits on an arc about the sensor itself (the inside
    of a ring) fit a circle that holds the sensor, which its own beams cross; and a disc's hits fitted with
    a beam of the scan passing through where the fit would be (something seen empty there) are refused."""
    rule = LidarMapRule(180, 1.5, 0.0, min_hits=1, fit="circle")
    ring = _arc((0.0, 0.0), 0.5, 0, 120, 20)
    assert rule.accept(ring, np.zeros_like(ring), _still((0.0, 0.0))) is None
    disc = _arc((0.0, 0.0), 0.25, -40, 40, 12)
    origin = np.array([1.0, 0.0])
    beam = Scan(origin, np.array([[-1.0, 0.0]]), np.array([1.5]), np.array([False]), 1.5)  # straight through
    assert rule.accept(disc, np.broadcast_to(origin, disc.shape), _still(origin)) is not None
    assert rule.accept(disc, np.broadcast_to(origin, disc.shape), beam) is None


def test_two_obstacles_hits_are_not_one_obstacle():
    """One obstacle or two: the hits of two discs side by side (5 cm apart), seen from one place, are
    refused as one (a beam to the far flanks enters their hull, and no circle or ellipse explains them),
    those of one disc are one; a piece of two discs is split at the jump between them."""
    world = _pair("discs", 0.05)
    detection = Lidar(beams=180, max_range=1.5)
    rule = LidarMapRule.of(detection)
    scan = cast(world, (0.0, -1.2), 180, 1.5)
    pts = scan.points
    origins = np.broadcast_to(scan.origin, pts.shape)
    assert not rule.one_obstacle(pts, origins, scan)
    left = pts[:, 0] < 0
    assert rule.one_obstacle(pts[left], origins[left], scan) and rule.one_obstacle(pts[~left], origins[~left], scan)
    clusters, _ = rule.update(HitClusters(), scan)
    assert len(clusters.clusters) == 2 and all(c.fit is not None for c in clusters.clusters)


def test_opposite_views_of_one_obstacle_become_one_cluster():
    """A disc seen from two opposite sides (arcs that do not meet): two scans, one cluster, one entry; a
    third scan that sees nothing new changes nothing (the same object back)."""
    world = World(DiscWorkspace((0.0, 0.0), 3.0), (DiscObstacle((0.0, 0.0), 0.3, known=False),))
    rule = LidarMapRule(180, 1.5, fit="circle")
    clusters = HitClusters()
    for pose in ((1.0, 0.0), (-1.0, 0.0)):
        clusters, _ = rule.update(clusters, cast(world, pose, 180, 1.5))
    assert len(clusters.clusters) == 1 and abs(clusters.clusters[0].fit.radius - 0.3) < 1e-9
    again, change = rule.update(clusters, cast(world, (-1.0, 0.0), 180, 1.5))
    assert again is clusters and change is None


def _disc_scanned_with_noise(times: int = 150):
    disc = DiscObstacle((0.0, 0.0), 0.3, known=False)
    world = World(DiscWorkspace((0.0, 0.0), 3.0), (disc,))
    rule = LidarMapRule(180, 1.5, 0.01, fit="circle")
    clusters, rng = HitClusters(), np.random.default_rng(5)
    for n in range(times):
        th = rng.uniform(-0.6, 0.6)
        pose = 0.9 * np.array([np.cos(th), np.sin(th)])
        clusters, _ = rule.update(clusters, cast(world, pose, 180, 1.5, 0.01, np.random.default_rng(n)))
    return disc, clusters


def test_a_hit_seen_again_is_dropped_whatever_its_range_error(monkeypatch):
    """The held hits of a disc scanned 150 times from nearby poses with 1 cm of range noise scatter about
    the disc no more than the noise does (mean squared distance below sigma^2: the geometric distance is
    the range error times the cosine of the incidence; measured 0.58 sigma^2), and stay one cluster.
    Dropping instead the hits that lie within 1 cm of a held one keeps those the noise moved away
    (measured: 1.40 sigma^2, and two clusters)."""
    from navesc_drake.model import lidar_map

    disc, clusters = _disc_scanned_with_noise()
    (cluster,) = clusters.clusters
    spread = float(np.mean(disc.signed_distance(*cluster.points.T) ** 2)) / 0.01**2
    assert len(cluster.points) > 50 and 0.3 < spread < 1.0
    monkeypatch.setattr(lidar_map, "_seen_pairs", lambda held, pts, directions, res, gate: np.hypot(*(held - pts).T) <= res)
    disc, by_distance = _disc_scanned_with_noise()
    spread = float(np.mean(disc.signed_distance(*by_distance.clusters[0].points.T) ** 2)) / 0.01**2
    assert spread > 1.2


# ---- the sweep's map columns ---------------------------------------------------------------------------


@pytest.mark.slow
def test_a_sweep_run_reports_its_map_against_the_true_obstacles():
    """``run_one`` on a lidar base: the row holds the final map's entries, the unknown obstacles, those
    matched, duplicates and phantoms (entries = matched + duplicates + phantoms), as ``map_accuracy``
    gives for that run; a known map has none of them; and the totals per grid point add the rows up."""
    from navesc_drake.app.sweep import MAP_FIELDS, run_one, summarize_rows
    from navesc_drake.config.random_worlds import RandomWorldConfig, random_world
    from navesc_drake.config.sweep_spec import apply

    base = load_scenario("particle_lidar")
    generator = dataclasses.asdict(RandomWorldConfig(unknown=True))
    row = run_one(base.to_yaml(), generator, {"lidar_noise": 0.01}, 3, 30.0)
    sc = dataclasses.replace(random_world(apply(base, {"lidar_noise": 0.01}), RandomWorldConfig(unknown=True), 3),
                             duration=30.0)
    assert sc.detection.noise_std == 0.01
    r = simulate(sc)
    acc = map_accuracy(sc.make_world(), r.final_map, 0, sc.navigation.inflation)
    assert {field: row[field] for field in MAP_FIELDS} == {field: acc[key] for field, key in MAP_FIELDS.items()}
    assert row["map_entries"] == row["obstacles_matched"] + row["duplicates"] + row["phantoms"] >= 1
    assert row["unknown_obstacles"] == 5
    known = run_one(load_scenario("particle_static").to_yaml(), dataclasses.asdict(RandomWorldConfig()), {}, 3, 5.0)
    assert all(known[field] is None for field in MAP_FIELDS)

    sweep = types.SimpleNamespace(points=[{}], base=base)  # the two attributes summarize_rows reads
    (total,) = summarize_rows(sweep, [dict(row, point=0), dict(row, point=0)])
    assert all(total[field] == 2 * row[field] for field in MAP_FIELDS)


@pytest.mark.slow
def test_the_bundled_lidar_noise_sweep_and_its_grid_field(tmp_path):
    """lidar_noise: four range noise levels on 20 unknown worlds of particle_lidar; the grid field sets
    the lidar's noise_std, and on a base without a lidar it is a one-line error naming the field."""
    from navesc_drake.config.sweep_spec import load_sweep
    from navesc_drake.errors import ScenarioError

    sweep = load_sweep("lidar_noise")
    assert sweep.varied == ["lidar_noise"] and sweep.spec.worlds.count == 20 and len(sweep.runs()) == 80
    assert [sweep.scenario(p, 0).detection.noise_std for p in sweep.points] == [0.0, 0.01, 0.02, 0.03]
    spec = tmp_path / "bad.yaml"
    spec.write_text("base: particle_static\nworlds: {count: 2}\ngrid:\n  lidar_noise: [0.01]\n")
    with pytest.raises(ScenarioError) as err:
        load_sweep(spec)
    assert err.value.field == "grid.lidar_noise" and "\n" not in str(err.value)
