"""The paper's blocks as Drake LeafSystems, one per module, each with named ports and its equation in its
docstring: ``sensing`` (source sensor, the sensor models (sample-and-hold, quantiser, dropout, latency), navigation function, log barrier, obstacle detector, collision
monitor), ``esc`` (high-pass filters, demodulator-integrators, averaged model) and ``plants`` (particle,
wheeled base, tracking controller, differential drive and its offset-point controller). The model systems are scalar-generic (float, AutoDiffXd, Expression);
the event-driven detector and monitor are float only. The systems know nothing of each other: the builders
in ``navesc_drake.wiring`` connect them."""

from .esc.averaged_model import AveragedModel, AveragedModel_
from .esc.demodulator_integrator import DemodulatorIntegrator, DemodulatorIntegrator_
from .esc.discrete_demodulator_integrator import DiscreteDemodulatorIntegrator, DiscreteDemodulatorIntegrator_
from .esc.discrete_high_pass_filter import DiscreteHighPassFilter, DiscreteHighPassFilter_
from .esc.high_pass_filter import HighPassFilter, HighPassFilter_
from .esc.normalized_demodulator_integrator import NormalizedDemodulatorIntegrator, NormalizedDemodulatorIntegrator_
from .plants.base_command import BaseCommand, BaseCommand_
from .plants.offset_point_controller import OffsetPointController, OffsetPointController_
from .plants.particle_plant import ParticlePlant, ParticlePlant_
from .plants.tracking_controller import TrackingController, TrackingController_
from .plants.unicycle_plant import UnicyclePlant, UnicyclePlant_
from .plants.wheeled_plant import WheeledPlant, WheeledPlant_
from .sensing.collision_monitor import CollisionMonitor
from .sensing.dropout import Dropout, Dropout_
from .sensing.latency import Latency, Latency_
from .sensing.log_barrier import LogBarrier, LogBarrier_
from .sensing.navigation_function import NavigationFunction, NavigationFunction_
from .sensing.obstacle_detector import MapState, ObstacleDetector
from .sensing.quantizer import Quantizer, Quantizer_
from .sensing.sample_hold import SampleHold, SampleHold_
from .sensing.source_sensor import SourceSensor, SourceSensor_
from .sensing.source_trajectory import SourceTrajectory, SourceTrajectory_

__all__ = [
    "AveragedModel", "AveragedModel_", "BaseCommand", "BaseCommand_", "CollisionMonitor", "DemodulatorIntegrator",
    "DemodulatorIntegrator_", "DiscreteDemodulatorIntegrator", "DiscreteDemodulatorIntegrator_", "Dropout", "Dropout_",
    "DiscreteHighPassFilter", "DiscreteHighPassFilter_", "HighPassFilter", "HighPassFilter_", "Latency", "Latency_", "LogBarrier",
    "LogBarrier_", "MapState", "NavigationFunction", "NavigationFunction_", "NormalizedDemodulatorIntegrator",
    "NormalizedDemodulatorIntegrator_", "ObstacleDetector", "OffsetPointController", "OffsetPointController_", "ParticlePlant", "ParticlePlant_", "Quantizer", "Quantizer_", "SampleHold", "SampleHold_", "SourceSensor",
    "SourceSensor_", "SourceTrajectory", "SourceTrajectory_", "TrackingController", "TrackingController_",
    "UnicyclePlant", "UnicyclePlant_", "WheeledPlant", "WheeledPlant_",
]
