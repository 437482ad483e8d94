"""navesc_drake: source seeking with scalar measurements among convex obstacles, in Drake.

The Rimon-Koditschek navigation function built from a scalar measurement of the source potential,
minimised by a 2-D sinusoidal extremum-seeking loop (Angelico, Chamon, Paternain, Ribeiro, Pappas).

Layers, each importing only those before it: ``model`` (pure maths), ``systems`` (LeafSystems),
``config`` (scenarios as data), ``wiring`` (builders), ``sim`` (running), ``analysis``, ``app`` (CLI,
sweeps, figures). The names below are the public API.
"""

from .config.loading import bundled_scenarios, load_scenario, parse_scenario
from .config.random_worlds import RandomWorldConfig, random_world
from .config.scenario import Scenario
from .errors import ScenarioError
from .model.disc import DiscObstacle, DiscWorkspace
from .model.ellipse import EllipseObstacle
from .model.navigation import ObstacleMap, phi_and_gradient, phi_from_f0
from .model.source_field import SourceField
from .model.world import World
from .sim.result import Result
from .sim.simulation import simulate, simulate_side_by_side
from .systems import (
    AveragedModel,
    AveragedModel_,
    CollisionMonitor,
    DemodulatorIntegrator,
    DemodulatorIntegrator_,
    DiscreteDemodulatorIntegrator,
    DiscreteDemodulatorIntegrator_,
    DiscreteHighPassFilter,
    DiscreteHighPassFilter_,
    HighPassFilter,
    HighPassFilter_,
    LogBarrier,
    LogBarrier_,
    NavigationFunction,
    NavigationFunction_,
    NormalizedDemodulatorIntegrator,
    NormalizedDemodulatorIntegrator_,
    ObstacleDetector,
    ParticlePlant,
    ParticlePlant_,
    SourceSensor,
    SourceSensor_,
    SourceTrajectory,
    SourceTrajectory_,
    TrackingController,
    TrackingController_,
    BaseCommand,
    BaseCommand_,
    WheeledPlant,
    WheeledPlant_,
)
from .wiring.diagrams import build_diagram, build_probe_loop, build_side_by_side
from .wiring.esc_loop import EscLoop, add_esc_loop

__all__ = [
    "BaseCommand", "BaseCommand_",
    "AveragedModel", "AveragedModel_", "CollisionMonitor", "DemodulatorIntegrator", "DemodulatorIntegrator_",
    "DiscObstacle", "DiscWorkspace", "DiscreteDemodulatorIntegrator", "DiscreteDemodulatorIntegrator_",
    "DiscreteHighPassFilter", "DiscreteHighPassFilter_", "EllipseObstacle", "EscLoop", "HighPassFilter",
    "HighPassFilter_", "LogBarrier", "LogBarrier_", "NavigationFunction", "NavigationFunction_",
    "NormalizedDemodulatorIntegrator", "NormalizedDemodulatorIntegrator_", "ObstacleDetector", "ObstacleMap",
    "ParticlePlant", "ParticlePlant_", "RandomWorldConfig", "Result", "Scenario", "ScenarioError",
    "SourceField", "SourceSensor", "SourceSensor_", "SourceTrajectory", "SourceTrajectory_", "TrackingController", "TrackingController_", "WheeledPlant",
    "WheeledPlant_", "World", "add_esc_loop", "build_diagram", "build_probe_loop", "build_side_by_side",
    "bundled_scenarios", "load_scenario", "parse_scenario", "phi_and_gradient", "phi_from_f0", "random_world",
    "simulate", "simulate_side_by_side",
]
