"""One validation pass over a Scenario: every problem is a ScenarioError whose text is one line,
``FILE: FIELD: problem``. ``validate`` runs the checks in order (world, source, ESC, navigation, robot,
detection, run settings, points); ``ensure_valid`` skips a scenario already validated unchanged."""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.analysis import GetIntegrationSchemes

from ..errors import ScenarioError
from ..model.detection import LIDAR_FITS, Lidar, Proximity

__all__ = ["ensure_valid", "validate"]


class _Checker:
    """Raises on the first problem, naming the field."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, field: str, problem: str):
        raise ScenarioError(problem, field, self.source)

    def vec2(self, field: str, v) -> None:
        if len(v) != 2:
            self.fail(field, f"expected 2 numbers [x, y], got {len(v)}")
        if not all(math.isfinite(c) for c in v):
            self.fail(field, "must be finite")

    def positive(self, field: str, v) -> None:
        if not (math.isfinite(v) and v > 0):
            self.fail(field, f"must be positive, got {v:g}")

    def non_negative(self, field: str, v, note: str = "") -> None:
        if not (math.isfinite(v) and v >= 0):
            self.fail(field, f"must be >= 0{note}, got {v:g}")

    def problems(self, prefix: str, problems) -> None:
        for field, problem in problems:
            self.fail(f"{prefix}.{field}", problem)


def _overlap(a, b) -> bool:
    """Whether two obstacles intersect (closures): bounding discs first, then boundary samples."""
    if math.dist(a.center, b.center) > a.bounding_radius + b.bounding_radius:
        return False
    pa, pb = a.outline(720), b.outline(720)
    return bool(np.min(b.beta(*pa.T)) <= 0 or np.min(a.beta(*pb.T)) <= 0)


def _check_world(c: _Checker, sc) -> None:
    ws = sc.world.workspace
    c.vec2("world.workspace.center", ws.center)
    c.positive("world.workspace.radius", ws.radius)
    for i, o in enumerate(sc.world.obstacles):
        c.vec2(f"world.obstacles[{i}].center", o.center)
        c.problems(f"world.obstacles[{i}]", o.problems())
    world = sc.make_world()
    for i, o in enumerate(world.obstacles):
        f = f"world.obstacles[{i}]"
        if np.min(world.workspace.beta(*o.outline(360).T)) <= 0:
            c.fail(f, f"obstacle at {list(o.center)} leaves the workspace")
        for j in range(i):
            if _overlap(o, world.obstacles[j]):
                c.fail(f, f"obstacle overlaps world.obstacles[{j}]")


def _check_source(c: _Checker, sc) -> None:
    s = sc.source
    c.vec2("source.q", s.q)
    c.positive("source.q[0]", s.q[0])
    c.positive("source.q[1]", s.q[1])
    c.vec2("source.position", s.position)
    for i, w in enumerate(s.waypoints):
        c.vec2(f"source.waypoints[{i}]", w)
    if s.waypoints:
        c.positive("source.speed", s.speed)
    c.non_negative("source.noise_std", s.noise_std)
    c.positive("source.noise_period", s.noise_period)
    c.non_negative("source.start_time", s.start_time)


def _check_esc(c: _Checker, sc) -> None:
    e = sc.esc
    c.positive("esc.omega", e.omega)
    c.positive("esc.alpha", e.alpha)
    c.positive("esc.h", e.h)
    if not math.isfinite(e.C) or e.C == 0:
        c.fail("esc.C", f"must be a nonzero number (C < 0 descends), got {e.C:g}")
    c.problems("esc.loop", e.loop.problems())


def _check_navigation(c: _Checker, sc) -> None:
    nav = sc.navigation
    grows = nav.k_policy.name != "fixed"
    unknown_world_rule = nav.k == 0 and grows and not any(o.known for o in sc.world.obstacles)
    if not unknown_world_rule:
        if nav.k == 0 and grows:
            c.fail("navigation.k", "k = 0 (phi_0 = 0.1 f0 / (0.1 f0 + beta_0)) needs every obstacle unknown")
        c.positive("navigation.k", nav.k)
    c.non_negative("navigation.inflation", nav.inflation)
    k_max = getattr(nav.k_policy, "k_max", None)
    if k_max is not None and k_max < 1:
        c.fail("navigation.k_policy.k_max", f"must be at least 1, got {k_max}")


def _check_detection(c: _Checker, sc) -> None:
    d = sc.detection
    if isinstance(d, Proximity):
        c.positive("detection.range", d.range)
    if isinstance(d, Lidar):
        for name in ("beams", "max_range", "rate", "min_hits"):
            c.positive(f"detection.{name}", getattr(d, name))
        c.non_negative("detection.noise_std", d.noise_std)
        if d.fit not in LIDAR_FITS:
            c.fail("detection.fit", f"unknown fit {d.fit!r}; one of " + ", ".join(LIDAR_FITS))


def _check_run(c: _Checker, sc) -> None:
    c.problems("robot", getattr(sc.robot, "problems", list)())
    c.vec2("start", sc.start)
    c.positive("duration", sc.duration)
    c.positive("goal_tolerance", sc.goal_tolerance)
    c.positive("log_period", sc.log_period)
    if sc.simulator.integration_scheme not in GetIntegrationSchemes():
        c.fail("simulator.integration_scheme", f"unknown scheme {sc.simulator.integration_scheme!r}; one of "
               + ", ".join(GetIntegrationSchemes()))
    c.positive("simulator.max_step_size", sc.simulator.max_step_size)


def _check_points(c: _Checker, sc) -> None:
    """The start, the source and its waypoints lie in the free space (and outside the inflated map)."""
    world = sc.make_world()
    s = sc.source
    inflation = sc.navigation.inflation
    points = [("start", sc.start), ("source.position", s.position)]
    points += [(f"source.waypoints[{i}]", w) for i, w in enumerate(s.waypoints)]
    for field, p in points:
        if world.workspace.signed_distance(p[0], p[1]) <= 0:
            c.fail(field, f"{list(p)} is outside the workspace")
        for i, o in enumerate(world.obstacles):
            if o.signed_distance(p[0], p[1]) <= 0:
                c.fail(field, f"{list(p)} is inside world.obstacles[{i}]")
            if o.known and inflation > 0 and o.inflated(inflation).beta(p[0], p[1]) <= 0:
                c.fail(field, f"{list(p)} is inside world.obstacles[{i}] inflated by navigation.inflation")


CHECKS = (_check_world, _check_source, _check_esc, _check_navigation, _check_detection, _check_run, _check_points)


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
