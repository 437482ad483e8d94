"""navesc_drake: source seeking with scalar measurements among convex obstacles, in Drake.

The Rimon-Koditschek navigation function built from a scalar measurement of the source potential,
minimised by a 2-D sinusoidal extremum-seeking loop (Angelico, Chamon, Paternain, Ribeiro, Pappas).
"""

from .builder import EscLoop, add_esc_loop, build_diagram
from .demodulator_integrator import DemodulatorIntegrator, DemodulatorIntegrator_
from .errors import ScenarioError
from .high_pass_filter import HighPassFilter, HighPassFilter_
from .log_barrier import LogBarrier, LogBarrier_
from .navigation import ObstacleMap, phi_and_gradient, phi_from_f0
from .navigation_function import NavigationFunction, NavigationFunction_
from .normalized_demodulator_integrator import NormalizedDemodulatorIntegrator, NormalizedDemodulatorIntegrator_
from .particle_plant import ParticlePlant, ParticlePlant_
from .random_worlds import RandomWorldConfig, random_world
from .scenario import Scenario, bundled_scenarios, load_scenario, parse_scenario
from .simulation import Result, simulate
from .source_field import SourceField
from .source_sensor import SourceSensor, SourceSensor_
from .world import DiscObstacle, DiscWorkspace, World

__all__ = [
    "DemodulatorIntegrator",
    "DemodulatorIntegrator_",
    "DiscObstacle",
    "DiscWorkspace",
    "EscLoop",
    "HighPassFilter",
    "HighPassFilter_",
    "LogBarrier",
    "LogBarrier_",
    "NavigationFunction",
    "NavigationFunction_",
    "NormalizedDemodulatorIntegrator",
    "NormalizedDemodulatorIntegrator_",
    "ObstacleMap",
    "ParticlePlant",
    "ParticlePlant_",
    "RandomWorldConfig",
    "Result",
    "Scenario",
    "ScenarioError",
    "SourceField",
    "SourceSensor",
    "SourceSensor_",
    "World",
    "add_esc_loop",
    "random_world",
    "build_diagram",
    "bundled_scenarios",
    "load_scenario",
    "parse_scenario",
    "phi_and_gradient",
    "phi_from_f0",
    "simulate",
]
