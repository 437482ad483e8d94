"""Seeded random worlds of discs, or of spheres in space: the generator behind ``navesc sweep``.

One world per seed (numpy's PCG64 from ``seed``), by rejection sampling, in this order:

1. the source, uniform in the central square |x|, |y| <= ``source_half_width``;
2. the start, uniform on the circle of radius ``start_radius`` about the centre;
3. ``obstacles`` discs, radius uniform in [``radius_min``, ``radius_max``], centre uniform in the disc of
   radius ``workspace_radius - radius - gap``; a candidate is kept if it stays ``gap`` away from the wall
   and from the discs kept so far, and ``point_clearance`` away from the source and the start.

A base scenario in space (its workspace centre has three coordinates) gets a world in space the same way:
the source uniform in the central cube, the start uniform on the sphere of radius ``start_radius``, and
spheres with centres uniform in the ball (planar worlds are drawn exactly as before).

A candidate is redrawn until it fits (at most 10,000 tries per disc, then the whole world is redrawn from
the next draws of the same generator), so a seed always gives the same world. The obstacles are known to
the agent, or with ``unknown`` to be discovered by the base scenario's detection model.
The defaults: radius 3 m, five obstacles of radius 0.15 to 0.35 m, start on the
circle of radius 2.3 m, source in the central 2 m square; the gaps are our choice.

The base scenario's robot is kept clear as well (``_keep_out``), whatever the generator's gaps: an obstacle
is also redrawn unless q(0) = start - alpha e_y (where the steered point starts), the start and the source lie
outside it inflated by ``navigation.inflation`` (the navigation function's free space), the footprint at
t = 0 about its centre (for a unicycle its axle, ``offset`` behind q(0)) clears it, and so does the robot at
rest on the source (a unicycle's axle anywhere within ``offset`` of it); a world whose start footprint
leaves the workspace is redrawn. A unicycle (a base with ``start_pose``) starts facing the source: ``heading_deg`` is
set to the direction from q(0) to the source (no draw, so the obstacles are the same as for a holonomic
robot with the same generator). The bundled mecanum and omni sweeps' ``point_clearance`` already exceeds
these distances, so their worlds are unchanged, seed for seed.
"""



import dataclasses
import math

import numpy as np

from ..model import unicycle
from .obstacles import Disc, Sphere
from .rules import problems_of, rule
from .scenario import Scenario, WorkspaceConfig

__all__ = ["RandomWorldConfig", "facing", "random_world"]


MAX_GENERATOR_LENGTH = 1e4  # our choice: the largest length a generator field may give [m] (squares stay finite)
_LENGTHS = ("workspace_radius", "radius_min", "radius_max", "start_radius", "source_half_width", "gap",
            "point_clearance")
_RULES = ((_LENGTHS[:4], rule(lambda v: v > 0, "must be positive, got {v:g}")),
          (_LENGTHS[4:], rule(lambda v: v >= 0, "must be >= 0, got {v:g}")),
          (_LENGTHS, rule(lambda v: v <= MAX_GENERATOR_LENGTH,  # NaN fails here too
                          f"must be finite and at most {MAX_GENERATOR_LENGTH:g} m, got {{v:g}}")))


@dataclasses.dataclass
class RandomWorldConfig:
    """The generator's parameters (see the module docstring)."""

    workspace_radius: float = 3.0
    obstacles: int = 5
    radius_min: float = 0.15
    radius_max: float = 0.35
    start_radius: float = 2.3
    source_half_width: float = 1.0
    gap: float = 0.1  # our choice: between two obstacles, and between an obstacle and the wall [m]
    point_clearance: float = 0.3  # our choice: between an obstacle and the start or the source [m]
    # the obstacles are unknown to the agent, to be discovered by the base scenario's detection model
    unknown: bool = False

    def check(self) -> list[tuple[str, str]]:
        """(field, problem) for every parameter that cannot make a world."""
        out = problems_of(self, _RULES)
        if out:
            return out
        if self.obstacles < 0:
            out.append(("obstacles", f"must be >= 0, got {self.obstacles}"))
        if self.radius_max < self.radius_min:
            out.append(("radius_max", f"must be >= radius_min = {self.radius_min:g}"))
        if self.start_radius >= self.workspace_radius:
            out.append(("start_radius", f"must be < workspace_radius = {self.workspace_radius:g}"))
        if self.source_half_width * math.sqrt(2) >= self.workspace_radius:
            out.append(("source_half_width", "the source square must lie inside the workspace"))
        return out


def _in_disc(reach: float, rng: np.random.Generator) -> np.ndarray:
    """A point uniform in the disc of radius ``reach`` about the origin."""
    rho, th = reach * math.sqrt(rng.uniform()), rng.uniform(0.0, 2.0 * math.pi)
    return np.array([rho * math.cos(th), rho * math.sin(th)])


def _in_ball(reach: float, rng: np.random.Generator) -> np.ndarray:
    """A point uniform in the ball of radius ``reach`` about the origin (in space)."""
    u = rng.normal(size=3)
    return reach * rng.uniform() ** (1.0 / 3.0) * u / np.linalg.norm(u)


def _reach(footprint) -> float:
    """How far the footprint extends from the robot's centre [m] (a rectangle's half-diagonal)."""
    return max(float(footprint.radius), float(footprint.turn_radius))


def facing(base: Scenario, start, source) -> float:
    """The heading [deg] from q(0) = start - alpha e_y (where the steered point starts) to the source."""
    q0 = np.asarray(start, dtype=float) - np.array([0.0, base.esc.alpha])
    d = np.asarray(source, dtype=float) - q0
    return math.degrees(math.atan2(d[1], d[0]))


def _keep_out(base: Scenario, cfg: RandomWorldConfig, source: np.ndarray, start: np.ndarray):
    """([(point, distance)], fits): the points an obstacle's boundary must keep ``distance`` away from, and
    whether the start footprint lies inside the workspace. The steered point q(0) = start - alpha e_y, the
    start and the source outside every obstacle inflated by ``navigation.inflation`` (the navigation
    function's free space); the footprint at t = 0 about its centre (a unicycle's axle, ``offset`` behind
    q(0), facing the source) clear of every obstacle; and the robot at rest on the source clear of it (a
    unicycle's axle anywhere within ``offset`` of it)."""
    reach, inflation = _reach(base.make_footprint()), float(base.navigation.inflation)
    q0 = start.copy()
    q0[1] -= base.esc.alpha  # q(0) = start + alpha z(0), z(0) = (0, -1), where the validation places it
    centre, offset = q0, 0.0
    if hasattr(base.robot, "start_pose") and len(start) == 2:  # a unicycle: the axle behind its steered point
        heading = math.radians(facing(base, start, source))
        centre = np.array(unicycle.start_pose(q0, heading, base.robot.offset)[:2])
        offset = float(base.robot.offset)
    points = [(q0, inflation), (start, inflation), (centre, reach), (source, max(inflation, offset + reach))]
    return points, float(np.linalg.norm(centre)) + reach < cfg.workspace_radius


def _draw(cfg: RandomWorldConfig, rng: np.random.Generator, space: bool = False, base: Scenario = None):
    """(source, start, [(centre, radius)]) of one world, or None if an obstacle found no place. In space the
    source is in the central cube, the start on the sphere of radius start_radius, the centres in the ball.
    With ``base``, the robot's footprint is kept clear as well (``_keep_out``)."""
    source = rng.uniform(-cfg.source_half_width, cfg.source_half_width, 3 if space else 2)
    if space:
        direction = rng.normal(size=3)
        start = cfg.start_radius * direction / np.linalg.norm(direction)
    else:
        angle = rng.uniform(0.0, 2.0 * math.pi)
        start = cfg.start_radius * np.array([math.cos(angle), math.sin(angle)])
    keep_out = [(source, cfg.point_clearance), (start, cfg.point_clearance)]  # (point, distance) to keep clear of
    if base is not None:
        robot, fits = _keep_out(base, cfg, source, start)
        if not fits:
            return None
        keep_out += robot
    shapes: list[tuple[np.ndarray, float]] = []
    for _ in range(cfg.obstacles):
        for _ in range(10_000):
            r = rng.uniform(cfg.radius_min, cfg.radius_max)
            reach = cfg.workspace_radius - r - cfg.gap
            if reach <= 0:
                continue
            c = (_in_ball if space else _in_disc)(reach, rng)
            if any(np.linalg.norm(c - p) < r + d for p, d in keep_out):
                continue
            if any(np.linalg.norm(c - c2) < r + r2 + cfg.gap for c2, r2 in shapes):
                continue
            shapes.append((c, r))
            break
        else:
            return None
    return source, start, shapes


def random_world(base: Scenario, cfg: RandomWorldConfig, seed: int) -> Scenario:
    """``base`` with the workspace, obstacles, source and start of world ``seed`` (name ``world_<seed>``)."""
    rng = np.random.default_rng(seed)
    space = base.dimension == 3
    for _ in range(100):
        drawn = _draw(cfg, rng, space, base)
        if drawn is not None:
            break
    else:
        raise ValueError(f"random world {seed}: no layout found; fewer or smaller obstacles needed (or a start farther "
                         "from the wall, for the robot's footprint)")
    source, start, discs = drawn
    sc = dataclasses.replace(base, name=f"world_{seed}")
    shape = Sphere if space else Disc
    sc.world = dataclasses.replace(
        base.world,
        workspace=WorkspaceConfig(center=[0.0] * base.dimension, radius=cfg.workspace_radius),
        obstacles=[shape(center=[float(v) for v in c], radius=float(r), known=not cfg.unknown) for c, r in discs],
    )
    sc.source = dataclasses.replace(base.source, position=[float(v) for v in source], waypoints=[])
    sc.start = [float(v) for v in start]
    if hasattr(base.robot, "start_pose") and not space:  # a unicycle starts facing the source
        sc.robot = dataclasses.replace(base.robot, heading_deg=facing(base, start, source))
    return sc
