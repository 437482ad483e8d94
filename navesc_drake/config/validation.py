"""One validation pass over a Scenario: every problem is a ScenarioError whose text is one line,
``FILE: FIELD: problem``. ``validate`` runs the checks in order (world, source, ESC, navigation, detection,
robot and run settings, points); ``ensure_valid`` skips a scenario already validated unchanged.

Every number must be finite and in range, and the numbers must make sense together. The ranges are our
choice, wide enough for any physical run and narrow enough that nothing overflows, hangs or fills the
memory: lengths within ``MAX_LENGTH``, at most ``MAX_OBSTACLES`` obstacles, at most ``MAX_PERIODS`` dither
periods and ``MAX_SAMPLES`` logged samples a run, k at most ``K_MAX`` (beyond it the compiled path's
f0^k underflows and phi reads 0 far from the source)."""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.analysis import GetIntegrationSchemes

from ..errors import ScenarioError
from ..model.detection import LIDAR_FITS, Lidar, Proximity
from ..model.footprint import clearance_rows_of
from ..model.shapes import TOUCH, containment_margin, overlap_margin
from .esc import Attenuating, Newton
from .obstacles import Sphere
from .robots import Particle, Unicycle
from .rules import SEED
from .sensors import chain_problems, sample_period

__all__ = ["K_MAX", "MAX_LENGTH", "MIN_POSITIVE", "MAX_OBSTACLES", "MAX_PERIODS", "MAX_SAMPLES", "ensure_valid", "validate"]

MAX_LENGTH = 1e4  # m: coordinates, radii, ranges, tolerances
MAX_OBSTACLES = 500
MAX_PERIODS = 1e6  # dither periods a run (the fast path takes about 8 steps a period)
MAX_SAMPLES = 2e6  # logged samples a run (a few hundred MB of arrays)
K_MAX = 100.0
MIN_POSITIVE = 1e-6  # the smallest positive length, time, gain or weight (below it squares and inverses overflow)
MAX_STEPS = 1e7  # the integrator's steps a run can be forced to take (duration / max_step_size, / noise_period)
LIMITS = {  # field: (lowest, highest), for positive quantities with no natural length scale
    "esc.omega": 1e4, "esc.h": 1e5, "esc.C": 1e6, "source.q": 1e6, "source.speed": 1e3, "source.noise_std": 1e3,
    "esc.loop.speed": 1e3, "esc.loop.speed_filter": 1e5, "detection.beams": 1e4, "detection.rate": 1e3,
    "robot.tracking_gain": 1e4, "robot.linear_limit": 1e2, "duration": 1e6,
    "navigation.k0_weight": 1e6,
}


class _Checker:
    """Raises on the first problem, naming the field."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, field: str, problem: str):
        raise ScenarioError(problem, field, self.source)

    def vec2(self, field: str, v, n: int = 2) -> None:
        """A point of the scenario's dimension n (2: [x, y]; 3: [x, y, z]), finite and in range."""
        if len(v) != n:
            self.fail(field, f"expected {n} numbers {'[x, y]' if n == 2 else '[x, y, z]'}, got {len(v)}")
        if not all(math.isfinite(c) for c in v):
            self.fail(field, "must be finite")
        if max(abs(c) for c in v) > MAX_LENGTH:
            self.fail(field, f"coordinates must be within {MAX_LENGTH:g} m")

    def positive(self, field: str, v, high: float | None = None) -> None:
        if not math.isfinite(v):
            self.fail(field, f"must be finite, got {v:g}")
        if not v > 0:
            self.fail(field, f"must be positive, got {v:g}")
        if v < MIN_POSITIVE:
            self.fail(field, f"must be at least {MIN_POSITIVE:g}, got {v:g}")
        high = LIMITS.get(field.split("[")[0], MAX_LENGTH) if high is None else high
        if v > high:
            self.fail(field, f"must be at most {high:g}, got {v:g}")

    def non_negative(self, field: str, v, note: str = "") -> None:
        if not (math.isfinite(v) and v >= 0):
            self.fail(field, f"must be >= 0{note}, got {v:g}")
        if v > LIMITS.get(field, MAX_LENGTH):
            self.fail(field, f"must be at most {LIMITS.get(field, MAX_LENGTH):g}, got {v:g}")

    def problems(self, prefix: str, problems) -> None:
        for field, problem in problems:
            self.fail(f"{prefix}.{field}", problem)


def _contact(margin: float) -> str:
    return "touches" if margin >= -TOUCH else "overlaps"


def _check_world(c: _Checker, sc) -> None:
    ws = sc.world.workspace
    if len(ws.center) not in (2, 3):
        c.fail("world.workspace.center", f"expected [x, y] (a planar world) or [x, y, z] (a world in space), "
               f"got {len(ws.center)} numbers")
    n = len(ws.center)
    c.vec2("world.workspace.center", ws.center, n)
    c.positive("world.workspace.radius", ws.radius)
    if len(sc.world.obstacles) > MAX_OBSTACLES:
        c.fail("world.obstacles", f"at most {MAX_OBSTACLES} obstacles, got {len(sc.world.obstacles)}")
    for i, o in enumerate(sc.world.obstacles):
        c.vec2(f"world.obstacles[{i}].center", o.center, n)
        planar = getattr(type(o), "DIMENSION", n)
        if planar != n:
            c.fail(f"world.obstacles[{i}]", f"!{type(o).__name__} is a shape {'in the plane' if planar == 2 else 'in space'}, "
                   f"the world is {'planar' if n == 2 else 'in space'}: "
                   + ("write !Sphere or !Ellipsoid" if n == 3 else "write !Disc or !Ellipse"))
        c.problems(f"world.obstacles[{i}]", o.problems())
    world = sc.make_world()
    _check_disjoint(c, world.workspace, world.obstacles, "")
    inflation = sc.navigation.inflation
    if inflation > 0:  # the agent's map holds every obstacle inflated, once discovered
        c.non_negative("navigation.inflation", inflation)
        _check_disjoint(c, world.workspace, tuple(o.inflated(inflation) for o in world.obstacles),
                        " inflated by navigation.inflation")


def _check_disjoint(c: _Checker, workspace, obstacles, how: str) -> None:
    """Each obstacle strictly inside the workspace and no two meeting, exactly (``model.shapes``'s margins);
    touching counts as meeting: the navigation function needs disjoint closed obstacles inside the open
    workspace. The pairs whose bounding discs meet are tested, all at once."""
    inside = containment_margin(obstacles, workspace.center, workspace.radius)
    for i in np.flatnonzero(inside <= TOUCH)[:1]:
        where = "touches the wall" if inside[i] >= -TOUCH else "leaves the workspace"
        c.fail(f"world.obstacles[{i}]", f"obstacle at {list(obstacles[i].center)}{how} {where} (every obstacle must "
               "lie strictly inside it)")
    if len(obstacles) < 2:
        return
    centers = np.array([o.center for o in obstacles], dtype=float)
    reach = np.array([o.bounding_radius for o in obstacles], dtype=float)
    both = reach[:, None] + reach[None, :]
    gap = np.hypot(*(centers[:, None, :] - centers[None, :, :]).transpose(2, 0, 1)) - both
    # candidate pairs a < b: their bounding discs meet, or miss by less than 1e-6 of their size (our choice:
    # a margin over the rounding of this distance; the exact test decides)
    b, a = np.nonzero(np.tril(gap <= 1e-6 * both, k=-1))
    if not len(a):
        return
    margin = overlap_margin([obstacles[i] for i in a], [obstacles[j] for j in b])
    met = np.flatnonzero(margin <= TOUCH)
    if len(met):
        k = met[np.lexsort((a[met], b[met]))[0]]  # the lowest pair: by the later obstacle, then the earlier
        c.fail(f"world.obstacles[{b[k]}]", f"obstacle{how} {_contact(margin[k])} world.obstacles[{a[k]}]{how} (the "
               "navigation function needs disjoint closed obstacles)")


def _check_source(c: _Checker, sc) -> None:
    s = sc.source
    n = len(sc.world.workspace.center)
    if len(s.q) != n:
        c.fail("source.q", f"expected {n} numbers {'[q_x, q_y]' if n == 2 else '[q_x, q_y, q_z]'} (one per axis of "
               f"the world), got {len(s.q)}")
    c.vec2("source.position", s.position, n)
    for i, w in enumerate(s.waypoints):
        c.vec2(f"source.waypoints[{i}]", w, n)
    if s.waypoints:
        c.positive("source.speed", s.speed)
    c.non_negative("source.noise_std", s.noise_std)
    c.positive("source.noise_period", s.noise_period, high=LIMITS["duration"])
    c.non_negative("source.start_time", s.start_time)
    c.problems("source", SEED("noise_seed", s.noise_seed))
    for i in range(n):
        c.positive(f"source.q[{i}]", s.q[i])
    _check_field(c, sc, n)
    c.problems("source", chain_problems(s.sensor))


def _check_field(c: _Checker, sc, n: int) -> None:
    """The field's own parameters (finite, positive where they must be), and what the world asks of them."""
    f = sc.source.field
    c.problems("source.field", f.problems())
    q = getattr(f, "q", None)
    if q and len(q) != n:
        c.fail("source.field.q", f"expected {n} numbers (one per axis of the world), got {len(q)}")
    wind = getattr(f, "wind", None)
    if wind is not None and len(wind) != n:
        c.fail("source.field.wind", f"expected {n} numbers (one per axis of the world), got {len(wind)}")
    reach = 2.0 * sc.world.workspace.radius  # the farthest the robot gets from the source
    if wind is not None and 2.0 * reach * math.hypot(*wind) / (2.0 * f.diffusivity) > 700.0:
        c.fail("source.field.wind", f"|wind| / (2 diffusivity) = {math.hypot(*wind) / (2.0 * f.diffusivity):.3g} /m is "
               f"too steep for a workspace of radius {sc.world.workspace.radius:g} m: the plume upwind underflows "
               f"(at most {700.0 / (2.0 * reach):.3g} /m)")
    sigma = getattr(f, "sigma", None)
    if sigma is not None and reach**2 / (2.0 * sigma**2) > 700.0:
        c.fail("source.field.sigma", f"{sigma:g} m is too narrow for a workspace of radius "
               f"{sc.world.workspace.radius:g} m: exp(-r^2 / (2 sigma^2)) underflows (sigma >= {reach / math.sqrt(1400):.3g})")


def _check_esc(c: _Checker, sc) -> None:
    e = sc.esc
    for name in ("omega", "alpha", "h"):
        c.positive(f"esc.{name}", getattr(e, name))
    if not math.isfinite(e.C) or e.C == 0:
        c.fail("esc.C", f"must be a nonzero number (C < 0 descends), got {e.C:g}")
    c.problems("esc.loop", e.loop.problems())
    if getattr(e.loop, "commands_twist", False) and not isinstance(sc.robot, Unicycle):
        c.fail("esc.loop", f"!{type(e.loop).__name__} commands a unicycle's forward speed and turn rate "
               f"(robot: !Unicycle {{...}}), got !{type(sc.robot).__name__}")
    if isinstance(e.loop, (Newton, Attenuating)) and not isinstance(sc.robot, Particle):
        c.fail("esc.loop", f"!{type(e.loop).__name__} runs the velocity-actuated particle (robot: !Particle {{}}), "
               f"got !{type(sc.robot).__name__}")
    if isinstance(e.loop, Attenuating) and not e.loop.alpha_min < e.alpha:
        c.fail("esc.loop.alpha_min", f"must be below esc.alpha = {e.alpha:g}, got {e.loop.alpha_min:g}")
    if e.is_discrete:
        c.positive("esc.loop.sample_ratio", e.loop.sample_ratio, high=1e3)
        if e.loop.sample_ratio < 2:
            c.fail("esc.loop.sample_ratio", f"must be at least 2 (below it the samples alias the dither), "
                   f"got {e.loop.sample_ratio:g}")
    for name in ("speed", "speed_filter"):
        if hasattr(e.loop, name):
            c.positive(f"esc.loop.{name}", getattr(e.loop, name))
    if e.alpha >= sc.world.workspace.radius:
        c.fail("esc.alpha", f"the dither amplitude must be smaller than the workspace radius, got {e.alpha:g}")
    if abs(e.C) > LIMITS["esc.C"]:
        c.fail("esc.C", f"|C| must be at most {LIMITS['esc.C']:g}, got {e.C:g}")


def _check_navigation(c: _Checker, sc) -> None:
    nav = sc.navigation
    grows = nav.k_policy.name != "fixed"
    unknown_world_rule = nav.k == 0 and grows and not any(o.known for o in sc.world.obstacles)
    if not unknown_world_rule:
        if nav.k == 0 and grows:
            c.fail("navigation.k", "k = 0 (phi_0 = w f0 / (w f0 + beta_0)) needs every obstacle unknown")
        if nav.k > K_MAX:
            c.fail("navigation.k", f"at most {K_MAX:g} (the compiled path's f0^k underflows beyond it), got {nav.k:g}")
        c.positive("navigation.k", nav.k)
    c.non_negative("navigation.inflation", nav.inflation)
    c.positive("navigation.k0_weight", nav.k0_weight, high=LIMITS["navigation.k0_weight"])
    k_max = getattr(nav.k_policy, "k_max", None)
    if k_max is not None and not 1 <= k_max <= K_MAX:
        c.fail("navigation.k_policy.k_max", f"must be from 1 to {K_MAX:g}, got {k_max}")
    if k_max is not None and nav.k > k_max:
        c.fail("navigation.k", f"must be at most navigation.k_policy.k_max = {k_max}, got {nav.k:g}")
    least = getattr(nav.k_policy, "barrier_gap", None)
    if least is not None and not 0.0 <= least < 1.0:
        c.fail("navigation.k_policy.barrier_gap", f"must be in [0, 1), got {least}")


def _check_detection(c: _Checker, sc) -> None:
    d = sc.detection
    if isinstance(d, Proximity):
        c.positive("detection.range", d.range)
    if isinstance(d, Lidar):
        for name in ("beams", "max_range", "rate", "min_hits"):
            c.positive(f"detection.{name}", getattr(d, name))
        if d.min_hits > d.beams:
            c.fail("detection.min_hits", f"must be at most detection.beams = {d.beams}, got {d.min_hits}")
        c.non_negative("detection.noise_std", d.noise_std)
        if not 0 <= d.seed < 2**63:
            c.fail("detection.seed", f"must be from 0 to 2^63 - 1, got {d.seed}")
        if d.fit not in LIDAR_FITS:
            c.fail("detection.fit", f"unknown fit {d.fit!r}; one of " + ", ".join(LIDAR_FITS))


def _check_run(c: _Checker, sc) -> None:
    c.problems("robot", getattr(sc.robot, "problems", list)())
    for name in ("linear_limit", "time_constant"):
        if hasattr(sc.robot, name):
            c.positive(f"robot.{name}", getattr(sc.robot, name))
    if hasattr(sc.robot, "tracking_gain"):  # 0: feed-forward only, the ESC's velocity sent as cmd_vel
        c.non_negative("robot.tracking_gain", sc.robot.tracking_gain, " (0: feed-forward only)")
    c.vec2("start", sc.start, len(sc.world.workspace.center))
    c.positive("duration", sc.duration)
    c.positive("goal_tolerance", sc.goal_tolerance)
    c.positive("reach_hold_s", sc.reach_hold_s, high=LIMITS["duration"])
    c.positive("log_period", sc.log_period, high=LIMITS["duration"])
    period = 2 * math.pi / sc.esc.omega
    if sc.log_period > period:
        c.fail("log_period", f"must be at most the dither period 2 pi / omega = {period:.4g} s "
               f"(so that the samples show the dither and the clearance), got {sc.log_period:g}")
    if sc.duration / sc.log_period > MAX_SAMPLES:
        c.fail("log_period", f"{sc.duration / sc.log_period:.3g} samples over the run; at most {MAX_SAMPLES:g}")
    if sc.duration / period > MAX_PERIODS:
        c.fail("duration", f"{sc.duration / period:.3g} dither periods; at most {MAX_PERIODS:g}")
    _check_simulator(c, sc)


def _check_simulator(c: _Checker, sc) -> None:
    s = sc.simulator
    if s.integration_scheme not in GetIntegrationSchemes():
        c.fail("simulator.integration_scheme", f"unknown scheme {s.integration_scheme!r}; one of "
               + ", ".join(GetIntegrationSchemes()))
    c.positive("simulator.max_step_size", s.max_step_size, high=LIMITS["duration"])
    if s.use_error_control and not (math.isfinite(s.accuracy) and 1e-12 <= s.accuracy < 1):
        c.fail("simulator.accuracy", f"must be in (0, 1), at least 1e-12, with use_error_control, got {s.accuracy:g}")
    if sc.duration / s.max_step_size > MAX_STEPS:
        c.fail("simulator.max_step_size", f"{sc.duration / s.max_step_size:.3g} steps at the least; at most {MAX_STEPS:g}")
    if sc.source.noise_std > 0 and sc.duration / sc.source.noise_period > MAX_STEPS:
        c.fail("source.noise_period", f"{sc.duration / sc.source.noise_period:.3g} noise samples; at most {MAX_STEPS:g}")
    period = sample_period(sc.source.sensor)
    if period is not None and sc.duration / period > MAX_STEPS:
        c.fail("source.sensor", f"{sc.duration / period:.3g} sensor samples; at most {MAX_STEPS:g}")
    if not (math.isfinite(s.accuracy) and s.accuracy >= 0):
        c.fail("simulator.accuracy", f"must be >= 0, got {s.accuracy:g}")
    if s.start_time != 0:
        c.fail("simulator.start_time", f"runs start at t = 0 (the source's times are from 0), got {s.start_time:g}")
    if not (math.isfinite(s.target_realtime_rate) and s.target_realtime_rate >= 0):
        c.fail("simulator.target_realtime_rate", f"must be >= 0, got {s.target_realtime_rate:g}")


def _check_footprint(c: _Checker, sc) -> None:
    """The robot's real footprint at t = 0 (centred on q(0) = start + alpha z(0), or where the robot's
    ``start_pose`` puts its centre for q(0)) clear of everything."""
    world = sc.make_world()
    q0 = [sc.start[0], sc.start[1] - sc.esc.alpha] + list(sc.start[2:])
    heading = math.radians(getattr(sc.robot, "heading_deg", 0.0))
    if getattr(sc.esc.loop, "commands_twist", False):  # a unicycle seeker: its axle at the start itself
        q0 = list(sc.start)
    elif hasattr(sc.robot, "start_pose") and sc.dimension == 2:  # a unicycle: its axle behind the steered point
        *q0, heading = sc.robot.start_pose(q0)
    rows = clearance_rows_of(sc.make_footprint(), world, np.array([q0]), np.array([heading]))
    for row, d in enumerate(rows[:, 0]):
        if d <= 0:
            where = "the wall" if row == 0 else f"world.obstacles[{row - 1}]"
            c.fail("start", f"the robot at t = 0 (centred on [{', '.join(f'{v:g}' for v in q0)}]) touches {where}")


def _hits(world, inflation: float, meets) -> list[tuple]:
    """(first item, obstacle, kind, how) for each obstacle that some item meets, as ``meets(shape, kind)`` (a
    bool per item) finds; the obstacle as the checks see it: itself (kind 0), and as the map holds it once
    known (kind 1, inflated by ``inflation``)."""
    out = []
    for i, o in enumerate(world.obstacles):
        inflated = [(1, o.inflated(inflation), " inflated by navigation.inflation")] if inflation > 0 else []
        for kind, shape, how in [(0, o, "")] + inflated:
            hit = np.flatnonzero(meets(shape, kind))
            if len(hit):
                out.append((hit[0], i, kind, how))
    return out


def _inside(shape, *p: np.ndarray) -> np.ndarray:
    """``signed_distance <= 0`` at the points, computed only where beta is not clearly positive (an ellipse's
    distance is iterative): beta above 1e-9 of its depth at the centre (our choice: far above rounding) is
    outside for sure."""
    out = np.zeros(len(p[0]), dtype=bool)
    near = np.flatnonzero(shape.beta(*p) <= 1e-9 * abs(float(shape.beta(*shape.center))))
    if len(near):
        out[near] = np.asarray(shape.signed_distance(*(c[near] for c in p))) <= 0
    return out


def _check_points(c: _Checker, sc) -> None:
    """The start, the source and its waypoints lie in the free space (and outside the inflated map), all
    points against each obstacle at once (the first problem in the order of the points is named); then each
    segment of the source's path."""
    world = sc.make_world()
    s = sc.source
    inflation = sc.navigation.inflation
    points = [("start", sc.start), ("source.position", s.position)]
    points += [(f"source.waypoints[{i}]", w) for i, w in enumerate(s.waypoints)]
    xy = np.array([p for _, p in points], dtype=float)
    problems = []  # (point, obstacle (-1: the wall), kind, how): the first of each obstacle
    outside = np.flatnonzero(world.workspace.signed_distance(*xy.T) <= 0)
    if len(outside):
        problems.append((outside[0], -1, 0, ""))
    problems += _hits(world, inflation, lambda shape, kind: shape.beta(*xy.T) <= 0 if kind else _inside(shape, *xy.T))
    if problems:
        p, i, _, how = min(problems)
        field, point = points[p]
        c.fail(field, f"{list(point)} is outside the workspace" if i < 0 else
               f"{list(point)} is inside world.obstacles[{i}]{how}")
    _check_path(c, world, xy[1:], inflation)


def _check_path(c: _Checker, world, path: np.ndarray, inflation: float) -> None:
    """Each segment of the source's polyline (from source.position through the waypoints) clear of every
    obstacle, exactly (``segments_meet``); the workspace is convex, so segments between points inside it stay
    inside. The first segment along the path that meets an obstacle is named, by the waypoint it leads to."""
    if len(path) < 2:
        return
    starts, ends = path[:-1], path[1:]
    problems = _hits(world, inflation, lambda shape, kind: shape.segments_meet(starts, ends))
    if problems:
        k, i, _, how = min(problems)
        c.fail(f"source.waypoints[{k}]", f"the source's path from {starts[k].tolist()} to {ends[k].tolist()} "
               f"crosses world.obstacles[{i}]{how}")


def _check_space(c: _Checker, sc) -> None:
    """What a world in space runs today: the velocity-actuated particle, the quadrotor (or a registered
    robot with no wheels) under the paper's loop, continuous or sampled, with proximity detection, the
    lidar (sphere fits, of unknown spheres) or none; the rest is planar."""
    robot_space = getattr(type(sc.robot), "DIMENSION", None)
    if robot_space is not None and robot_space != sc.dimension:
        c.fail("robot", f"!{type(sc.robot).__name__} flies in space; its world's workspace centre is [x, y, z]")
    if sc.dimension == 2:
        return
    if sc.make_geometry() is not None:
        c.fail("robot", f"!{type(sc.robot).__name__} is a planar wheeled base; in space the robot is !Particle {{}} or !Quadrotor {{...}}")
    if sc.esc.is_normalized:
        c.fail("esc.loop", f"!{type(sc.esc.loop).__name__} is planar for now; in space the loop is !Paper {{}} "
               "or !Sampled {sample_ratio}")
    if isinstance(sc.detection, Lidar):
        if sc.detection.fit == "ellipse":
            c.fail("detection.fit", "in space the lidar's fits are spheres (no ellipsoid fit): fit: auto or circle")
        for i, o in enumerate(sc.world.obstacles):
            if not o.known and not isinstance(o, Sphere):
                c.fail(f"world.obstacles[{i}]", f"the lidar in space maps spheres only: an unknown "
                       f"!{type(o).__name__} would stay unmapped; make it known: true, or a !Sphere")


CHECKS = (_check_world, _check_source, _check_esc, _check_navigation, _check_detection, _check_run, _check_space,
          _check_points, _check_footprint)


def validate(scenario, source: str = "<scenario>"):
    """Raise ScenarioError for anything in ``scenario`` that cannot run; return the scenario.

    Args:
        scenario: a Scenario.
        source: the file (or other origin) named in the error.
    Returns:
        ``scenario``, marked as validated.
    """
    c = _Checker(source)
    for check in CHECKS:
        check(c, scenario)
    scenario.__dict__["_validated"] = repr(scenario)
    return scenario


def ensure_valid(scenario, source: str = "<scenario>"):
    """``validate`` unless this scenario was validated and has not changed since (its repr is the same)."""
    if scenario.__dict__.get("_validated") == repr(scenario):
        return scenario
    return validate(scenario, source)
