"""Scenarios are data: bundled YAML, round trips through `navesc show`, and construction in Python."""

import dataclasses

import pytest

from navesc_drake import Scenario, ScenarioError, bundled_scenarios, load_scenario, parse_scenario
from navesc_drake.config.loading import SCENARIO_DIR
from navesc_drake.config.obstacles import Disc as ObstacleConfig


def test_bundled_scenarios_match_the_paper():
    assert {"particle_static", "particle_moving"} <= set(bundled_scenarios())
    s = load_scenario("particle_static")
    assert (s.esc.omega, s.esc.alpha, s.esc.C, s.esc.h, s.navigation.k) == (40.0, 0.07, -10.0, 20.0, 6.0)
    assert s.world.workspace.radius == 3.0 and s.start == [0.0, 2.5]
    assert [tuple(o.center) for o in s.world.obstacles] == [(-1, 0), (-0.2, 1.2), (1, 0.7), (1, -1), (-0.5, -1)]
    assert all(o.radius == 0.25 and o.known for o in s.world.obstacles)
    m = load_scenario("particle_moving")
    assert m.source.speed == 0.2 and m.source.start_time == 10.0 and m.source.waypoints[-1] == [-0.47, 0.38]


@pytest.mark.parametrize("name", bundled_scenarios())
def test_every_value_in_a_bundled_file_says_where_it_comes_from(name):
    lines = (SCENARIO_DIR / f"{name}.yaml").read_text().splitlines()
    for line in lines:
        body = line.split("#")[0]
        if ":" in body and body.split(":", 1)[1].strip() and not body.strip().startswith("-"):
            key = body.split(":")[0].strip()
            if key in ("name", "description"):
                continue
            assert "#" in line and ("paper" in line or "our choice" in line), line


@pytest.mark.parametrize("name", bundled_scenarios())
def test_show_output_round_trips(name):
    s = load_scenario(name)
    again = parse_scenario(s.to_yaml())
    assert again.to_yaml() == s.to_yaml()
    assert dataclasses.replace(again, simulator=None) == dataclasses.replace(s, simulator=None)


@pytest.mark.parametrize("name", bundled_scenarios())
def test_every_bundled_scenario_reads_as_a_sweep_base(name):
    """A sweep's rows give each grid field of the base as plain data: a loop or k policy by its name and
    fields, a name-valued field (a seeker's ``measure``) as written, a number in %g."""
    import json

    from navesc_drake.config.sweep_spec import GRID_FIELDS, grid_value

    s = load_scenario(name)
    row = {key: grid_value({}, s, key) for key in GRID_FIELDS}
    json.dumps(row)
    loop = dataclasses.asdict(s.esc.loop)
    assert row["loop"].startswith(s.esc.loop.name) and all(f"{k}=" in row["loop"] for k in loop)
    if "measure" in loop:
        assert f"measure={loop['measure']}" in row["loop"]
    if name == "turtlebot_ring":
        assert row["loop"] == "turn_rate(speed=0.06, amplitude=0.2, measure=f0)"


def test_constructible_in_python():
    s = Scenario(name="two", world=dataclasses.replace(Scenario().world, obstacles=[ObstacleConfig([1.0, 1.0], 0.3)]))
    s.validate()
    assert s.make_obstacle_map().k == 6.0 and len(s.make_world().obstacles) == 1
    with pytest.raises(ScenarioError, match="world.obstacles"):
        Scenario(world=dataclasses.replace(s.world, obstacles=[ObstacleConfig([0.0, 2.5], 0.3)])).validate()


def test_unknown_obstacles_are_not_in_the_map_but_count_for_clearance():
    s = load_scenario("particle_static")
    s.world.obstacles[0].known = False
    assert len(s.make_obstacle_map().obstacles) == 4
    assert len(s.make_world().obstacles) == 5


def test_assumption_warnings():
    s = Scenario()
    assert s.warnings() == []
    s.esc.C = -200.0
    s.esc.omega, s.esc.h = 2.5 * 3.14159, 2.5 * 3.14159 / 2
    w = s.warnings()
    assert any("|C| = 200" in x for x in w)


def test_validation_runs_once_per_load(monkeypatch):
    """Loading validates; simulating a loaded, unchanged scenario does not validate again; a change does."""
    import navesc_drake.config.validation as validation

    calls = []
    real = validation.validate
    monkeypatch.setattr(validation, "validate", lambda sc, source="<scenario>": calls.append(source) or real(sc, source))
    from navesc_drake.config import loading

    monkeypatch.setattr(loading, "validate", validation.validate)
    s = load_scenario("particle_static")
    assert len(calls) == 1
    from navesc_drake import simulate

    simulate(s, duration=0.5)
    assert len(calls) == 1
    s.esc.alpha = 0.08
    simulate(s, duration=0.5)
    assert len(calls) == 2
