"""Scenarios are data: YAML files loaded into these dataclasses with pydrake's ``yaml_load_typed``.

The bundled scenarios live in ``navesc_drake/scenarios/``; every number from the paper carries a comment
there, and every number the paper does not give says that it is our choice. A Scenario is also
constructible in Python; the defaults are the paper's particle settings (Section V-A) with no obstacles.

``load_scenario`` checks the file before handing it to the typed loader (unknown or misspelt keys, wrong
types, with the path of the offending field), then checks the geometry and the gains; every problem is a
``ScenarioError`` whose text is one line: ``FILE: FIELD: problem``.
"""



import dataclasses
import math
import typing
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump_typed, yaml_load_data, yaml_load_typed
from pydrake.systems.analysis import GetIntegrationSchemes, SimulatorConfig

from .errors import ScenarioError
from .navigation import ObstacleMap
from .source_field import SourceField
from .world import DiscObstacle, DiscWorkspace, EllipseObstacle, World, inflate

Vec2 = list[float]


def _vec(*v):
    return dataclasses.field(default_factory=lambda: list(v))


@dataclasses.dataclass
class WorkspaceConfig:
    """The disc workspace: beta_0 = radius^2 - |p - center|^2."""

    center: Vec2 = _vec(0.0, 0.0)
    radius: float = 3.0


@dataclasses.dataclass
class ObstacleConfig:
    """A disc obstacle, beta_i = |p - center|^2 - radius^2; or, when ``semi_axes`` is given, an ellipse,
    beta_i = (p - c)^T A (p - c) - 1 with semi-axes [a, b] rotated by ``angle_deg``.
    ``known``: in the agent's map from the start (else it must be discovered)."""

    center: Vec2 = _vec(0.0, 0.0)
    radius: float = 0.25
    semi_axes: list[float] = dataclasses.field(default_factory=list)
    angle_deg: float = 0.0
    known: bool = True

    @property
    def is_ellipse(self) -> bool:
        return len(self.semi_axes) > 0


@dataclasses.dataclass
class WorldConfig:
    workspace: WorkspaceConfig = dataclasses.field(default_factory=WorkspaceConfig)
    obstacles: list[ObstacleConfig] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class SourceConfig:
    """f0 = q_x (x - x_s)^2 + q_y (y - y_s)^2; the source starts at ``position`` and, if ``waypoints`` are
    given, moves through them at ``speed`` from ``start_time`` on, stopping at the last one."""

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


@dataclasses.dataclass
class EscConfig:
    """The ESC loop: dither frequency omega [rad/s], amplitude alpha [m], gain C (< 0 descends), HPF cut-off h [rad/s]."""

    omega: float = 40.0
    alpha: float = 0.07
    C: float = -10.0
    h: float = 20.0
    # 0: the continuous ESC; > 0: the discretised ESC sampled at omega_s = sample_ratio * omega
    # (the paper's robot runs use 10).
    sample_ratio: float = 0.0
    # ``paper``: the paper's loop; ``normalized``: the non-stalling loop (LogBarrier psi = -log(1 - phi)
    # before the filter, NormalizedDemodulatorIntegrator capping the averaged speed near ``speed`` [m/s];
    # ``speed_filter`` [rad/s] low-passes e^2 for the normalisation). Continuous ESC only.
    loop: str = "paper"
    speed: float = 0.1
    speed_filter: float = 4.0

    @property
    def is_normalized(self) -> bool:
        return self.loop == "normalized"

    @property
    def is_discrete(self) -> bool:
        return self.sample_ratio > 0.0

    @property
    def sample_period(self) -> float:
        """T_s = 2 pi / omega_s (0 for the continuous ESC)."""
        return 2.0 * math.pi / (self.sample_ratio * self.omega) if self.is_discrete else 0.0


@dataclasses.dataclass
class NavigationConfig:
    """The navigation function: its order k and how k changes at a discovery (``k_policy``: fixed;
    increment, the paper's +1 per discovery; adaptive, the smallest k >= the current one whose phi has no
    local minimum but the source). ``inflation``: margin added to every obstacle in the agent's map
    (robot radius plus a guard). ``bumpless``: keep the measurement fed to the filter continuous at a map
    update (the filter reset)."""

    k: float = 6.0
    k_policy: str = "fixed"
    inflation: float = 0.0
    bumpless: bool = True
    adaptive_k_max: int = 30


@dataclasses.dataclass
class LidarConfig:
    """A 2-D range scanner ray-cast against the true obstacles."""

    beams: int = 180
    max_range: float = 1.5
    rate: float = 10.0  # scans per second
    noise_std: float = 0.0  # range noise [m]
    seed: int = 0
    min_hits: int = 8  # hits on an obstacle before it is mapped
    fit: str = "auto"  # circle | ellipse | auto (ellipse when the fitted axes differ by more than 5 %)


@dataclasses.dataclass
class DetectionConfig:
    """How unknown obstacles are discovered: none; proximity (exactly when the robot comes within
    ``range`` of an obstacle's boundary); lidar (see LidarConfig)."""

    model: str = "none"
    range: float = 0.5
    lidar: LidarConfig = dataclasses.field(default_factory=LidarConfig)


@dataclasses.dataclass
class FootprintConfig:
    """The robot's real outline: point, circle (radius) or rectangle (length x width, along the heading)."""

    shape: str = "point"
    radius: float = 0.0
    length: float = 0.0
    width: float = 0.0


@dataclasses.dataclass
class RobotConfig:
    """The plant: the velocity-actuated ``particle`` (the probe itself), or a wheeled base (``mecanum``:
    the MPO-500, ``omni``: the triple-omniwheel robot) following the probe reference with
    v = v_ref + tracking_gain (q_ref - q). ``linear_limit`` 0 takes the model's own (0.8 m/s norm for the
    MPO-500, 0.6 m/s per axis for the omni robot). ``anti_windup``: cap the ESC centre's speed |p_hat'| at
    the linear limit, so the integrator does not run away from a robot that cannot follow."""

    model: str = "particle"
    tracking_gain: float = 4.0
    linear_limit: float = 0.0
    time_constant: float = 0.05
    heading_deg: float = 0.0
    anti_windup: bool = True
    footprint: FootprintConfig = dataclasses.field(default_factory=FootprintConfig)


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
    detection: DetectionConfig = dataclasses.field(default_factory=DetectionConfig)
    robot: RobotConfig = dataclasses.field(default_factory=RobotConfig)
    start: Vec2 = _vec(0.0, 2.5)
    duration: float = 150.0
    goal_tolerance: float = 0.05
    log_period: float = 0.005
    simulator: SimulatorConfig = dataclasses.field(default_factory=_default_simulator)

    # -- the model objects this data describes ------------------------------------------------------
    def make_world(self) -> World:
        ws = DiscWorkspace(tuple(self.world.workspace.center), self.world.workspace.radius)
        obs = []
        for o in self.world.obstacles:
            if o.is_ellipse:
                obs.append(EllipseObstacle(tuple(o.center), tuple(o.semi_axes), math.radians(o.angle_deg), o.known))
            else:
                obs.append(DiscObstacle(tuple(o.center), o.radius, o.known))
        return World(ws, tuple(obs))

    def make_obstacle_map(self) -> ObstacleMap:
        """The agent's map at the start: the known obstacles, inflated by ``navigation.inflation``."""
        world = self.make_world()
        known = tuple(inflate(o, self.navigation.inflation) for o in world.known_obstacles())
        return ObstacleMap(world.workspace, known, float(self.navigation.k))

    def make_footprint(self):
        from .footprint import Footprint

        f = self.robot.footprint
        return Footprint(f.shape, f.radius, f.length, f.width)

    def make_geometry(self):
        """The WheelGeometry of a wheeled robot (None for the particle)."""
        r = self.robot
        if r.model == "particle":
            return None
        from .mecanum_plant import mecanum_geometry
        from .omni_plant import omni_geometry

        make = mecanum_geometry if r.model == "mecanum" else omni_geometry
        kwargs = {"time_constant": r.time_constant}
        if r.linear_limit > 0:
            kwargs["linear_limit"] = r.linear_limit
        return make(**kwargs)

    @property
    def is_wheeled(self) -> bool:
        return self.robot.model != "particle"

    @property
    def has_online_map(self) -> bool:
        """Whether the map changes during the run (some obstacle unknown and a detection model set)."""
        return self.detection.model != "none" and any(not o.known for o in self.world.obstacles)

    def make_source_field(self) -> SourceField:
        s = self.source
        return SourceField(
            q=tuple(s.q),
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
        e = self.esc
        return {
            "C_much_less_than_h": abs(e.C) <= 0.5 * e.h,
            "h_much_less_than_omega": e.h <= 0.5 * e.omega,
            "alpha_much_less_than_1": e.alpha <= 0.2,
        }

    def warnings(self) -> list[str]:
        e = self.esc
        text = {
            "C_much_less_than_h": f"|C| = {abs(e.C):g} is not << h = {e.h:g}",
            "h_much_less_than_omega": f"h = {e.h:g} is not << omega = {e.omega:g}",
            "alpha_much_less_than_1": f"alpha = {e.alpha:g} is not << 1",
        }
        out = [
            f"Theorem 1's assumption does not hold: {text[key]}; running anyway"
            for key, ok in self.assumption_report().items()
            if not ok
        ]
        if e.C > 0:
            out.append(f"C = {e.C:g} > 0 climbs phi (C < 0 descends); running anyway")
        if self.detection.model == "none" and any(not o.known for o in self.world.obstacles):
            out.append("some obstacles are unknown and detection.model is none: they are never discovered")
        return out

    def to_yaml(self) -> str:
        return yaml_dump_typed(self)

    # -- checks -------------------------------------------------------------------------------------
    def validate(self, source: str = "<scenario>") -> "Scenario":
        """Raise ScenarioError (one line: source, field, problem) for anything that cannot run."""

        def fail(field, problem):
            raise ScenarioError(problem, field, source)

        def vec2(field, v):
            if len(v) != 2:
                fail(field, f"expected 2 numbers [x, y], got {len(v)}")
            if not all(math.isfinite(c) for c in v):
                fail(field, "must be finite")

        def positive(field, v):
            if not (math.isfinite(v) and v > 0):
                fail(field, f"must be positive, got {v:g}")

        ws = self.world.workspace
        vec2("world.workspace.center", ws.center)
        positive("world.workspace.radius", ws.radius)
        for i, o in enumerate(self.world.obstacles):
            f = f"world.obstacles[{i}]"
            vec2(f + ".center", o.center)
            if o.is_ellipse:
                if len(o.semi_axes) != 2:
                    fail(f + ".semi_axes", f"expected 2 numbers [a, b], got {len(o.semi_axes)}")
                positive(f + ".semi_axes[0]", o.semi_axes[0])
                positive(f + ".semi_axes[1]", o.semi_axes[1])
            else:
                positive(f + ".radius", o.radius)
        world = self.make_world()
        for i, o in enumerate(world.obstacles):
            f = f"world.obstacles[{i}]"
            if np.min(world.workspace.beta(*o.outline(360).T)) <= 0:
                fail(f, f"obstacle at {list(o.center)} leaves the workspace")
            for j in range(i):
                if _overlap(o, world.obstacles[j]):
                    fail(f, f"obstacle overlaps world.obstacles[{j}]")
        s = self.source
        vec2("source.q", s.q)
        positive("source.q[0]", s.q[0])
        positive("source.q[1]", s.q[1])
        vec2("source.position", s.position)
        for i, w in enumerate(s.waypoints):
            vec2(f"source.waypoints[{i}]", w)
        if s.waypoints:
            positive("source.speed", s.speed)
        if not (math.isfinite(s.noise_std) and s.noise_std >= 0):
            fail("source.noise_std", f"must be >= 0, got {s.noise_std:g}")
        positive("source.noise_period", s.noise_period)
        if not (math.isfinite(s.start_time) and s.start_time >= 0):
            fail("source.start_time", f"must be >= 0, got {s.start_time:g}")
        positive("esc.omega", self.esc.omega)
        positive("esc.alpha", self.esc.alpha)
        positive("esc.h", self.esc.h)
        if not (math.isfinite(self.esc.sample_ratio) and self.esc.sample_ratio >= 0):
            fail("esc.sample_ratio", f"must be >= 0 (0: continuous ESC), got {self.esc.sample_ratio:g}")
        if self.esc.loop not in ESC_LOOPS:
            fail("esc.loop", f"unknown loop {self.esc.loop!r}; one of " + ", ".join(ESC_LOOPS))
        if self.esc.is_normalized:
            positive("esc.speed", self.esc.speed)
            positive("esc.speed_filter", self.esc.speed_filter)
            if self.esc.is_discrete:
                fail("esc.loop", "the normalized loop is continuous only (set esc.sample_ratio to 0)")
        if not math.isfinite(self.esc.C) or self.esc.C == 0:
            fail("esc.C", f"must be a nonzero number (C < 0 descends), got {self.esc.C:g}")
        nav = self.navigation
        if nav.k_policy not in K_POLICIES:
            fail("navigation.k_policy", f"unknown policy {nav.k_policy!r}; one of " + ", ".join(K_POLICIES))
        unknown_world_rule = nav.k == 0 and nav.k_policy != "fixed" and not any(o.known for o in self.world.obstacles)
        if not unknown_world_rule:
            if nav.k == 0 and nav.k_policy != "fixed":
                fail("navigation.k", "k = 0 (phi_0 = 0.1 f0 / (0.1 f0 + beta_0)) needs every obstacle unknown")
            positive("navigation.k", nav.k)
        if not (math.isfinite(nav.inflation) and nav.inflation >= 0):
            fail("navigation.inflation", f"must be >= 0, got {nav.inflation:g}")
        r = self.robot
        if r.model not in ROBOT_MODELS:
            fail("robot.model", f"unknown model {r.model!r}; one of " + ", ".join(ROBOT_MODELS))
        positive("robot.tracking_gain", r.tracking_gain)
        positive("robot.time_constant", r.time_constant)
        if not r.linear_limit >= 0:
            fail("robot.linear_limit", f"must be >= 0 (0: the model's own), got {r.linear_limit:g}")
        fp = r.footprint
        if fp.shape not in ("point", "circle", "rectangle"):
            fail("robot.footprint.shape", f"unknown shape {fp.shape!r}; one of point, circle, rectangle")
        if fp.shape == "circle":
            positive("robot.footprint.radius", fp.radius)
        if fp.shape == "rectangle":
            positive("robot.footprint.length", fp.length)
            positive("robot.footprint.width", fp.width)
        d = self.detection
        if d.model not in DETECTION_MODELS:
            fail("detection.model", f"unknown model {d.model!r}; one of " + ", ".join(DETECTION_MODELS))
        positive("detection.range", d.range)
        if d.model == "lidar":
            for name in ("beams", "max_range", "rate", "min_hits"):
                positive(f"detection.lidar.{name}", getattr(d.lidar, name))
            if not d.lidar.noise_std >= 0:
                fail("detection.lidar.noise_std", f"must be >= 0, got {d.lidar.noise_std:g}")
            if d.lidar.fit not in ("auto", "circle", "ellipse"):
                fail("detection.lidar.fit", f"unknown fit {d.lidar.fit!r}; one of auto, circle, ellipse")
        vec2("start", self.start)
        positive("duration", self.duration)
        positive("goal_tolerance", self.goal_tolerance)
        positive("log_period", self.log_period)
        if self.simulator.integration_scheme not in GetIntegrationSchemes():
            fail(
                "simulator.integration_scheme",
                f"unknown scheme {self.simulator.integration_scheme!r}; one of "
                + ", ".join(GetIntegrationSchemes()),
            )
        positive("simulator.max_step_size", self.simulator.max_step_size)
        points = [("start", self.start), ("source.position", s.position)]
        points += [(f"source.waypoints[{i}]", w) for i, w in enumerate(s.waypoints)]
        for field, p in points:
            if world.workspace.signed_distance(p[0], p[1]) <= 0:
                fail(field, f"{list(p)} is outside the workspace")
            for i, o in enumerate(world.obstacles):
                if o.signed_distance(p[0], p[1]) <= 0:
                    fail(field, f"{list(p)} is inside world.obstacles[{i}]")
                if o.known and nav.inflation > 0 and inflate(o, nav.inflation).beta(p[0], p[1]) <= 0:
                    fail(field, f"{list(p)} is inside world.obstacles[{i}] inflated by navigation.inflation")
        return self


K_POLICIES = ("fixed", "increment", "adaptive")
ESC_LOOPS = ("paper", "normalized")
ROBOT_MODELS = ("particle", "mecanum", "omni")
DETECTION_MODELS = ("none", "proximity", "lidar")


def _overlap(a, b) -> bool:
    """Whether two obstacles intersect (closures): bounding discs first, then boundary samples."""
    if math.dist(a.center, b.center) > a.bounding_radius + b.bounding_radius:
        return False
    pa, pb = a.outline(720), b.outline(720)
    return bool(np.min(b.beta(*pa.T)) <= 0 or np.min(a.beta(*pb.T)) <= 0)


# -- loading ------------------------------------------------------------------------------------------

SCENARIO_DIR = Path(__file__).parent / "scenarios"


def bundled_scenarios() -> list[str]:
    """Names of the scenarios shipped with the package."""
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))


def scenario_path(name_or_path: typing.Union[str, Path]) -> Path:
    """The YAML file for a bundled name or a path; ScenarioError if there is none."""
    text = str(name_or_path)
    if text in bundled_scenarios():
        return SCENARIO_DIR / f"{text}.yaml"
    path = Path(text)
    if path.is_file():
        return path
    if path.suffix in (".yaml", ".yml") or "/" in text or path.exists():
        raise ScenarioError("no such file" if not path.exists() else "not a file", "", text)
    raise ScenarioError(
        "not a bundled scenario (" + ", ".join(bundled_scenarios()) + ") nor a YAML file", "", text
    )


def _type_name(tp) -> str:
    origin = typing.get_origin(tp)
    if origin in (list, typing.List):
        return "a list"
    if dataclasses.is_dataclass(tp) or hasattr(tp, "__fields__"):
        return "a mapping"
    return {float: "a number", int: "an integer", bool: "true or false", str: "a string"}.get(
        tp, str(tp)
    )


def _fields_of(tp) -> dict[str, typing.Any]:
    if dataclasses.is_dataclass(tp):
        return typing.get_type_hints(tp)
    return {f.name: f.type for f in tp.__fields__}  # pydrake-bound structs such as SimulatorConfig


def _check_node(node, tp, path: str, source: str) -> None:
    """Walk raw YAML data against the schema type, naming the first offending field."""

    def fail(problem):
        raise ScenarioError(problem, path or "<top level>", source)

    origin = typing.get_origin(tp)
    if origin in (list, typing.List):
        if not isinstance(node, list):
            fail(f"expected {_type_name(tp)}, got {node!r}")
        (item,) = typing.get_args(tp)
        for i, v in enumerate(node):
            _check_node(v, item, f"{path}[{i}]", source)
        return
    if dataclasses.is_dataclass(tp) or hasattr(tp, "__fields__"):
        if not isinstance(node, dict):
            fail(f"expected a mapping, got {node!r}")
        fields = _fields_of(tp)
        for key, value in node.items():
            sub = f"{path}.{key}" if path else str(key)
            if key not in fields:
                raise ScenarioError(
                    "unknown key; expected one of " + ", ".join(fields), sub, source
                )
            _check_node(value, fields[key], sub, source)
        return
    if tp is bool:
        if not isinstance(node, bool):
            fail(f"expected true or false, got {node!r}")
    elif tp is float:
        if isinstance(node, bool) or not isinstance(node, (int, float)):
            fail(f"expected a number, got {node!r}")
    elif tp is int:
        if isinstance(node, bool) or not isinstance(node, int):
            fail(f"expected an integer, got {node!r}")
    elif tp is str:
        if not isinstance(node, str):
            fail(f"expected a string, got {node!r}")


def _yaml_problem(err: Exception) -> str:
    mark = getattr(err, "problem_mark", None)
    problem = getattr(err, "problem", None) or str(err).splitlines()[0]
    if mark is not None:
        return f"YAML syntax error at line {mark.line + 1}, column {mark.column + 1}: {problem}"
    return f"YAML syntax error: {problem}"


def parse_scenario(text: str, source: str = "<scenario>") -> Scenario:
    """A validated Scenario from YAML text."""
    try:
        raw = yaml_load_data(data=text) if text.strip() else {}
    except Exception as err:  # PyYAML's scanner/parser errors, as raised by pydrake's loader
        raise ScenarioError(_yaml_problem(err), "", source) from None
    if raw is None:
        raw = {}
    _check_node(raw, Scenario, "", source)
    try:
        scenario = yaml_load_typed(schema=Scenario, data=text)
    except Exception as err:  # the walk above should have caught it; keep the one-line promise anyway
        raise ScenarioError(str(err).splitlines()[0], "", source) from None
    return scenario.validate(source)


def load_scenario(name_or_path: typing.Union[str, Path]) -> Scenario:
    """A bundled scenario by name (``navesc list``) or a YAML file, validated."""
    path = scenario_path(name_or_path)
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as err:
        raise ScenarioError(f"cannot read: {err.strerror or err}", "", str(name_or_path)) from None
    return parse_scenario(text, str(name_or_path))
