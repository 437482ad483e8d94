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
"""



import dataclasses
import math

import numpy as np

from .obstacles import Disc, Sphere
from .scenario import Scenario, WorkspaceConfig

__all__ = ["RandomWorldConfig", "random_world"]


MAX_GENERATOR_LENGTH = 1e4  # our choice: the largest length a generator field may give [m] (squares stay finite)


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
        out = []
        for name in ("workspace_radius", "radius_min", "radius_max", "start_radius"):
            if not getattr(self, name) > 0:
                out.append((name, f"must be positive, got {getattr(self, name):g}"))
        for name in ("source_half_width", "gap", "point_clearance"):
            if not getattr(self, name) >= 0:
                out.append((name, f"must be >= 0, got {getattr(self, name):g}"))
        for name in ("workspace_radius", "radius_min", "radius_max", "start_radius", "source_half_width", "gap",
                     "point_clearance"):
            if not getattr(self, name) <= MAX_GENERATOR_LENGTH:  # NaN fails here too
                out.append((name, f"must be finite and at most {MAX_GENERATOR_LENGTH:g} m, got {getattr(self, name):g}"))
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


def _draw(cfg: RandomWorldConfig, rng: np.random.Generator, space: bool = False):
    """(source, start, [(centre, radius)]) of one world, or None if an obstacle found no place. In space the
    source is in the central cube, the start on the sphere of radius start_radius, the centres in the ball."""
    source = rng.uniform(-cfg.source_half_width, cfg.source_half_width, 3 if space else 2)
    if space:
        direction = rng.normal(size=3)
        start = cfg.start_radius * direction / np.linalg.norm(direction)
    else:
        angle = rng.uniform(0.0, 2.0 * math.pi)
        start = cfg.start_radius * np.array([math.cos(angle), math.sin(angle)])
    shapes: list[tuple[np.ndarray, float]] = []
    for _ in range(cfg.obstacles):
        for _ in range(10_000):
            r = rng.uniform(cfg.radius_min, cfg.radius_max)
            reach = cfg.workspace_radius - r - cfg.gap
            if reach <= 0:
                continue
            c = (_in_ball if space else _in_disc)(reach, rng)
            if np.linalg.norm(c - source) < r + cfg.point_clearance:
                continue
            if np.linalg.norm(c - start) < r + cfg.point_clearance:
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
        drawn = _draw(cfg, rng, space)
        if drawn is not None:
            break
    else:
        raise ValueError(f"random world {seed}: no layout found; fewer or smaller obstacles needed")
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
    return sc
