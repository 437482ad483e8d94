"""The random-world generator for a unicycle base (the TurtleBot3 Burger) and the bundled sweep
``unknown_worlds_turtlebot``: the start pose faces the source with its footprint clear of every obstacle and
the wall, the worlds are the mecanum sweep's seed for seed, and a few of them are run to the source."""

import dataclasses
import math

import numpy as np
import pytest

from navesc_drake.app.sweep import run_one
from navesc_drake.config.random_worlds import random_world
from navesc_drake.config.sweep_spec import load_sweep
from navesc_drake.model.footprint import clearance_rows_of

SEEDS = range(100)


@pytest.fixture(scope="module")
def sweep():
    return load_sweep("unknown_worlds_turtlebot")


@pytest.mark.parametrize("tight", [False, True])
def test_unicycle_worlds_start_facing_the_source_footprint_clear_and_are_seeded(sweep, tight):
    """With the sweep's generator, and with no point clearance at all (tight: the robot's own keep-out is
    then all that keeps the start footprint and the source clear: without it 2 of these 30 worlds put the
    footprint or the source on an obstacle)."""
    base, cfg = sweep.base, sweep.spec.worlds.generator
    if tight:
        cfg = dataclasses.replace(cfg, point_clearance=0.0, gap=0.1, obstacles=20, radius_max=0.5)
    assert base.robot.name == "unicycle" and sweep.spec.worlds.count == 100
    assert random_world(base, cfg, 7) == random_world(base, cfg, 7)  # deterministic by seed
    assert random_world(base, cfg, 7).world != random_world(base, cfg, 8).world
    least = math.inf
    for seed in (range(30) if tight else SEEDS):
        sc = random_world(base, cfg, seed)
        world = sc.make_world()
        assert len(world.obstacles) == cfg.obstacles and not any(o.known for o in sc.world.obstacles)
        q0 = np.array([sc.start[0], sc.start[1] - sc.esc.alpha])  # where the steered point starts
        x, y, theta = sc.robot.start_pose(q0)
        to_source = np.array(sc.source.position) - q0
        assert math.isclose(theta, math.atan2(to_source[1], to_source[0]), abs_tol=1e-12)  # facing the source
        assert math.isclose(math.hypot(x - q0[0], y - q0[1]), sc.robot.offset)  # the axle behind q(0)
        rows = clearance_rows_of(sc.make_footprint(), world, np.array([[x, y]]), np.array([theta]))[:, 0]
        assert np.all(rows > 0)  # the footprint about the axle clear of the wall (row 0) and every obstacle
        least = min(least, rows.min())
        for o in world.obstacles:  # q(0) and the source outside the inflated obstacles
            for p in (q0, sc.source.position):
                assert o.inflated(sc.navigation.inflation).distance_at(*p) > 0
    if not tight:
        assert least > 0.5  # the mecanum sweep's gaps leave the small Burger room to spare


def test_unicycle_worlds_are_the_mecanum_sweeps_worlds(sweep):
    """The same generator values give the same obstacles, start and source: only the robot differs."""
    mecanum = load_sweep("unknown_worlds_mecanum")
    assert mecanum.spec.worlds == sweep.spec.worlds
    for seed in range(0, 100, 9):
        a, b = sweep.scenario({}, seed), mecanum.scenario({}, seed)
        assert (a.world, a.start, a.source.position) == (b.world, b.start, b.source.position)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_sweep_worlds_reach_the_source(sweep, seed):
    row = run_one(sweep.base.to_yaml(), dataclasses.asdict(sweep.spec.worlds.generator), sweep.points[0], seed,
                  sweep.spec.duration, sweep.spec.stop_when_reached)
    assert row["reached"] and not row["collided"], row
    assert row["final_error_m"] <= sweep.base.goal_tolerance
    assert row["min_clearance_m"] > 0
    assert row["time_to_reach_s"] < sweep.spec.duration
