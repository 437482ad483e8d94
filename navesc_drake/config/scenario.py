"""Scenarios are data: YAML files loaded into these dataclasses with pydrake's ``yaml_load_typed``
(``config.loading``); every variant (obstacle shape, robot, ESC loop, k policy, detection model) is a
tagged union, written ``!Type {...}`` in YAML.

The bundled scenarios live in ``navesc_drake/config/scenarios/``; every number from the paper carries a
comment there, and every number the paper does not give says that it is our choice. A Scenario is also
constructible in Python; the defaults are the paper's particle settings (Section V-A) with no obstacles.
"""


import dataclasses

# no "from __future__ import annotations" here: pydrake's yaml_load_typed reads the field types at run time
from pydrake.common.yaml import yaml_dump_typed
from pydrake.systems.analysis import SimulatorConfig

from ..model.detection import Detection, NoDetection
from ..model.disc import DiscWorkspace
from ..model.k_policy import Fixed, KPolicy
from ..model.navigation import K0_WEIGHT, ObstacleMap
from ..model.source_field import SourceField
from ..model.world import World
from .esc import EscConfig
from .fields import FieldSpec, Quadratic
from .sensors import SensorSpec
from .obstacles import ObstacleSpec
from .robots import Particle, RobotSpec

__all__ = [
    "NavigationConfig", "Scenario", "SourceConfig", "WorkspaceConfig", "WorldConfig",
]

Vec2 = list[float]


def _vec(*v):
    return dataclasses.field(default_factory=lambda: list(v))


@dataclasses.dataclass
class WorkspaceConfig:
    """The disc workspace: beta_0 = radius^2 - |p - center|^2."""

    center: Vec2 = _vec(0.0, 0.0)
    radius: float = 3.0


@dataclasses.dataclass
class WorldConfig:
    """The workspace and the obstacles (``!Disc`` / ``!Ellipse`` entries)."""

    workspace: WorkspaceConfig = dataclasses.field(default_factory=WorkspaceConfig)
    obstacles: list[ObstacleSpec] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class SourceConfig:
    """f0 = q_x (x - x_s)^2 + q_y (y - y_s)^2; the source starts at ``position`` and, if ``waypoints`` are
    given, moves through them at ``speed`` from ``start_time`` on, stopping at the last one. ``field``: what
    the agent measures (``config.fields``: ``!Quadratic {}`` the f0 above, ``!Gaussian``, ``!InverseSquare``,
    ``!LogDistance``) and transforms into f0. ``sensor``: what the sensor does to the measured y before that
    transform, a list of models applied in order (``config.sensors``: ``!SampleHold``, ``!Quantized``,
    ``!Dropout``, ``!Latency``); empty (the default): y as the field gives it."""

    q: Vec2 = _vec(1.0, 1.0)
    position: Vec2 = _vec(0.0, 0.0)
    waypoints: list[Vec2] = dataclasses.field(default_factory=list)
    speed: float = 0.0
    start_time: float = 0.0
    # measurement noise: additive Gaussian on the sensed f0, std ``noise_std``, a new sample every
    # ``noise_period`` seconds (held in between), seeded by ``noise_seed``
    noise_std: float = 0.0
    noise_period: float = 0.005
    noise_seed: int = 0
    field: FieldSpec = dataclasses.field(default_factory=Quadratic)
    sensor: list[SensorSpec] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class NavigationConfig:
    """The navigation function's order k and how k changes at a discovery (``k_policy``: ``!Fixed {}``,
    ``!Increment {}`` the paper's +1 per discovery, ``!Adaptive {k_max}``). ``inflation``: margin added to
    every obstacle in the agent's map (robot radius plus a guard). ``bumpless``: keep the measurement fed
    to the filter continuous at a map update (the filter reset). ``k0_weight``: the weight w of
    phi_0 = w f0 / (w f0 + beta_0) while k = 0 (default 1, the k = 1 function of the empty map; the
    paper's is 0.1, ten times flatter at the source: ``model.navigation``)."""

    k: float = 6.0
    k_policy: KPolicy = dataclasses.field(default_factory=Fixed)
    inflation: float = 0.0
    bumpless: bool = True
    k0_weight: float = K0_WEIGHT


def _default_simulator() -> SimulatorConfig:
    # Our choice, measured (see README, "Integrator and accuracy"): RK5 with error control.
    return SimulatorConfig(integration_scheme="runge_kutta5", accuracy=1e-7, max_step_size=0.02)


@dataclasses.dataclass
class Scenario:
    """One run of the ESC + navigation-function loop."""

    name: str = "custom"
    description: str = ""
    world: WorldConfig = dataclasses.field(default_factory=WorldConfig)
    source: SourceConfig = dataclasses.field(default_factory=SourceConfig)
    esc: EscConfig = dataclasses.field(default_factory=EscConfig)
    navigation: NavigationConfig = dataclasses.field(default_factory=NavigationConfig)
    detection: Detection = dataclasses.field(default_factory=NoDetection)
    robot: RobotSpec = dataclasses.field(default_factory=Particle)
    start: Vec2 = _vec(0.0, 2.5)
    duration: float = 150.0
    goal_tolerance: float = 0.05
    # end the run once p_hat has stayed within goal_tolerance of the (resting) source for reach_hold_s
    stop_when_reached: bool = False
    reach_hold_s: float = 5.0
    # the scenario breaks Theorem 1's assumptions on purpose (the paper's robot gains): one note, not warnings
    waive_theorem_assumptions: bool = False
    log_period: float = 0.005
    simulator: SimulatorConfig = dataclasses.field(default_factory=_default_simulator)

    # -- the model objects this data describes ------------------------------------------------------
    def make_world(self) -> World:
        """The true World: the workspace and every obstacle (known or not), as model shapes."""
        ws = DiscWorkspace(tuple(self.world.workspace.center), self.world.workspace.radius)
        return World(ws, tuple(o.build() for o in self.world.obstacles))

    def make_obstacle_map(self) -> ObstacleMap:
        """The agent's map at the start: the known obstacles, inflated by ``navigation.inflation``."""
        world = self.make_world()
        known = tuple(o.inflated(self.navigation.inflation) for o in world.known_obstacles())
        return ObstacleMap(world.workspace, known, float(self.navigation.k), k0_weight=float(self.navigation.k0_weight))

    def make_footprint(self):
        """The robot's real outline (a ``model.footprint`` variant; the particle's is a Point)."""
        return self.robot.footprint

    def make_geometry(self):
        """The WheelGeometry of a wheeled robot (None for the particle)."""
        return self.robot.geometry()

    @property
    def dimension(self) -> int:
        """n: 2 for a planar world, 3 for a world in space (the workspace centre's length)."""
        return len(self.world.workspace.center)

    @property
    def is_wheeled(self) -> bool:
        """Whether the robot is a wheeled base (it has a WheelGeometry)."""
        return self.make_geometry() is not None

    @property
    def has_online_map(self) -> bool:
        """Whether the map changes during the run (some obstacle unknown and a detection model set)."""
        return not isinstance(self.detection, NoDetection) and any(not o.known for o in self.world.obstacles)

    def make_source_field(self) -> SourceField:
        """The SourceField of ``source`` (its f0, gradient and position over time)."""
        s = self.source
        n = self.dimension
        measurement = s.field.build(n)
        if measurement is not None:
            q = measurement.weights_for(n)
        else:
            q = tuple(s.field.q) if getattr(s.field, "q", None) else tuple(s.q)
        return SourceField(
            q=q,
            measurement=measurement,
            position=tuple(s.position),
            waypoints=tuple(tuple(w) for w in s.waypoints),
            speed=s.speed,
            start_time=s.start_time,
        )

    @property
    def epsilon(self) -> float:
        """alpha |C| / omega: the order of Theorem 1's safety guard sigma and of |p_hat - p_av|."""
        return self.esc.alpha * abs(self.esc.C) / self.esc.omega

    def assumption_report(self) -> dict[str, bool]:
        """Theorem 1's assumptions |C| << h << omega, alpha << 1, with our thresholds for '<<'
        (a factor of 2 for the gains, alpha <= 0.2 m): the paper's particle runs meet them,
        its robot runs (C = -200 against h = 3.9) do not."""
        return {key: holds for key, (holds, _) in self._assumptions().items()}

    def _assumptions(self) -> dict[str, tuple[bool, str]]:
        """{assumption: (whether it holds, how a warning says it does not)}, as ``assumption_report``."""
        e = self.esc
        return {
            "C_much_less_than_h": (abs(e.C) <= 0.5 * e.h, f"|C| = {abs(e.C):g} is not << h = {e.h:g}"),
            "h_much_less_than_omega": (e.h <= 0.5 * e.omega, f"h = {e.h:g} is not << omega = {e.omega:g}"),
            "alpha_much_less_than_1": (e.alpha <= 0.2, f"alpha = {e.alpha:g} is not << 1"),
        }

    def warnings(self) -> list[str]:
        """The lines ``navesc`` prints before a run: Theorem 1's assumptions that fail (or one note when the
        scenario waives them), a climbing C, a coarse sampled dither, a paced run, unknown obstacles never
        discovered."""
        e = self.esc
        broken = [text for holds, text in self._assumptions().values() if not holds]
        if broken and self.waive_theorem_assumptions:
            out = ["note: this scenario breaks Theorem 1's assumptions on purpose (" + "; ".join(broken) + ")"]
        else:
            out = [f"Theorem 1's assumption does not hold: {b}; running anyway" for b in broken]
        if e.C > 0:
            out.append(f"C = {e.C:g} > 0 climbs phi (C < 0 descends); running anyway")
        if self.esc.is_discrete and self.esc.loop.sample_ratio < 5:
            out.append(f"esc.loop.sample_ratio = {self.esc.loop.sample_ratio:g} samples the dither coarsely "
                       "(fewer than 5 samples a period); running anyway")
        rate = self.simulator.target_realtime_rate
        if rate > 0:
            out.append(f"simulator.target_realtime_rate = {rate:g} paces the run: each simulated second takes at "
                       f"least {1.0 / rate:.3g} s of wall time (0 runs as fast as it can)")
        if isinstance(self.detection, NoDetection) and any(not o.known for o in self.world.obstacles):
            out.append("some obstacles are unknown and detection is !NoDetection: they are never discovered")
        return out

    def to_yaml(self) -> str:
        """The scenario as YAML (``navesc show``), every field written out; a field-less variant that
        Drake's dumper would write as ``{}`` (the first type of its union) keeps its ``!Type`` tag."""
        variants = {"loop": self.esc.loop, "k_policy": self.navigation.k_policy, "detection": self.detection,
                    "robot": self.robot, "footprint": getattr(self.robot, "footprint", None)}
        lines = [
            "# A file may leave out any field: it then takes the default of Scenario() (the paper's particle run,",
            "# no obstacles), except each obstacle's centre and size: !Disc {center, radius}, !Ellipse {center, semi_axes}.",
        ] + yaml_dump_typed(self).splitlines()
        for i, line in enumerate(lines):
            key, _, value = line.strip().partition(": ")
            if value == "{}" and variants.get(key) is not None:
                lines[i] = line.replace(": {}", f": !{type(variants[key]).__name__} {{}}")
        return "\n".join(lines) + "\n"

    def validate(self, source: str = "<scenario>") -> "Scenario":
        """Raise ScenarioError (one line: source, field, problem) for anything that cannot run."""
        from .validation import validate

        return validate(self, source)
