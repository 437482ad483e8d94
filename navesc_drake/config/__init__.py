"""Scenarios and sweeps as data: the dataclasses (every variant a YAML tagged union), their loading and
their one validation pass, the bundled scenario and sweep files, and the random-world generator."""

from .loading import bundled_scenarios, load_scenario, parse_scenario
from .scenario import Scenario

__all__ = ["Scenario", "bundled_scenarios", "load_scenario", "parse_scenario"]
