"""navesc_drake: source seeking with scalar measurements among convex obstacles, in Drake.

The Rimon-Koditschek navigation function built from a scalar measurement of the source potential,
minimised by a 2-D sinusoidal extremum-seeking loop (Angelico, Chamon, Paternain, Ribeiro, Pappas).

Layers, each importing only those before it: ``model`` (pure maths), ``systems`` (LeafSystems),
``config`` (scenarios as data), ``wiring`` (builders), ``sim`` (running), ``analysis``, ``app`` (CLI,
sweeps, figures). The names below are what a script needs: load a scenario, build its Diagram, simulate
it, analyse it. The LeafSystems are in ``navesc_drake.systems``, the shapes in ``navesc_drake.model``.
"""

from .analysis.floquet import FloquetAnalysis, floquet_analysis
from .analysis.linearization import AveragedLinearization, linearize_averaged
from .config.loading import bundled_scenarios, load_scenario, parse_scenario
from .config.random_worlds import RandomWorldConfig, random_world
from .config.scenario import Scenario
from .errors import ScenarioError
from .model.navigation import ObstacleMap, phi_and_gradient
from .model.source_field import SourceField
from .model.world import World
from .sim.result import Result
from .sim.simulation import simulate, simulate_continuous_and_discrete, simulate_side_by_side
from .wiring.diagrams import Built, build_continuous_and_discrete, build_diagram, build_side_by_side

__all__ = [
    "AveragedLinearization",
    "Built",
    "FloquetAnalysis",
    "ObstacleMap",
    "RandomWorldConfig",
    "Result",
    "Scenario",
    "ScenarioError",
    "SourceField",
    "World",
    "build_continuous_and_discrete",
    "build_diagram",
    "build_side_by_side",
    "bundled_scenarios",
    "floquet_analysis",
    "linearize_averaged",
    "load_scenario",
    "parse_scenario",
    "phi_and_gradient",
    "random_world",
    "simulate",
    "simulate_continuous_and_discrete",
    "simulate_side_by_side",
]
