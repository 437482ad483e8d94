"""Variants are behaviour, not flags: a test-only variant of each kind (an obstacle shape with no quadric
form, an ESC loop, a demodulation, a robot) is one class and one registration, loads from YAML by its tag,
runs on the default compiled path, agrees with the modular Diagram, and does what its equations say."""

import contextlib
import dataclasses
import math

import numpy as np
import pytest
from pydrake.systems.analysis import SimulatorConfig
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from navesc_drake import parse_scenario, simulate, simulate_side_by_side
from navesc_drake.config import variants as registry
from navesc_drake.errors import ScenarioError
from navesc_drake.model.ellipse import EllipseObstacle
from navesc_drake.model.footprint import Point
from navesc_drake.systems.esc.demodulator_integrator import DemodulatorIntegrator
from navesc_drake.systems.esc.high_pass_filter import HighPassFilter
from navesc_drake.systems._scalar import basic_vector
from navesc_drake.wiring import loops, robots
from navesc_drake.wiring.names import Port

TIGHT = SimulatorConfig(integration_scheme="runge_kutta5", accuracy=1e-10, max_step_size=0.005)


# -- a shape with no quadric form: the superellipse ((x - cx)/a)^4 + ((y - cy)/b)^4 <= 1 -------------------


@dataclasses.dataclass
class Superellipse:
    """The spec and the shape at once: beta = (dx/a)^4 + (dy/b)^4 - 1, scalar-generic, with no quadric
    form. Distances are to the inscribed polygon of ``VERTICES`` boundary points (exactly 1-Lipschitz,
    within 1e-5 m of the curve); the exact tests use the circumscribed ellipse (a, b) 2^(1/4)
    (conservative)."""

    VERTICES = 720
    center: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0])
    semi_axes: list[float] = dataclasses.field(default_factory=lambda: [0.3, 0.2])
    known: bool = True

    def build(self):
        return self

    def problems(self):
        return []

    # the navigation function's part
    def beta(self, x, y):
        u = (x - self.center[0]) / self.semi_axes[0]
        v = (y - self.center[1]) / self.semi_axes[1]
        return u * u * u * u + v * v * v * v - 1.0

    def grad_beta(self, x, y):
        a, b = self.semi_axes
        u, v = (x - self.center[0]) / a, (y - self.center[1]) / b
        return 4.0 * u * u * u / a, 4.0 * v * v * v / b

    def quadric(self):
        return None

    # geometry, in floats
    def outline(self, n: int = 200) -> np.ndarray:
        s = np.linspace(0.0, 2.0 * np.pi, n)
        c, si = np.cos(s), np.sin(s)
        return np.column_stack([self.center[0] + self.semi_axes[0] * np.sign(c) * np.sqrt(np.abs(c)),
                                self.center[1] + self.semi_axes[1] * np.sign(si) * np.sqrt(np.abs(si))])

    def signed_distance(self, x, y):
        shape = np.shape(np.asarray(x, dtype=float) + np.asarray(y, dtype=float))
        p = np.column_stack([np.ravel(np.broadcast_to(x, shape)), np.ravel(np.broadcast_to(y, shape))])
        poly = self.outline(self.VERTICES + 1)
        a, v = poly[:-1], poly[1:] - poly[:-1]
        out = np.empty(len(p))
        for i in range(0, len(p), 512):
            d = p[i : i + 512, None, :] - a[None]
            s = np.clip(np.sum(d * v, axis=2) / np.sum(v * v, axis=1), 0.0, 1.0)
            out[i : i + 512] = np.sqrt(np.min(np.sum((d - s[..., None] * v) ** 2, axis=2), axis=1))
        inside = self.beta(p[:, 0], p[:, 1]) < 0
        return np.where(inside, -out, out).reshape(shape)

    def distance_at(self, x: float, y: float) -> float:
        return float(self.signed_distance(x, y))

    def _ellipse(self) -> EllipseObstacle:
        return EllipseObstacle(tuple(self.center), tuple(2 ** 0.25 * np.asarray(self.semi_axes)), 0.0, self.known)

    def frame(self):
        return self._ellipse().frame()

    def segments_meet(self, starts, ends):
        return self._ellipse().segments_meet(starts, ends)

    @property
    def bounding_radius(self) -> float:
        return 2 ** 0.25 * max(self.semi_axes)

    @property
    def inradius(self) -> float:
        return min(self.semi_axes)

    @property
    def curvature_radius(self) -> float:
        return 0.0  # the second-order bound then assumes nothing of the boundary's bending

    def inflated(self, margin: float):
        if margin != 0.0:
            raise NotImplementedError("a superellipse grown by a margin is not a superellipse")
        return self

    def same_as(self, other, tolerance: float) -> bool:
        return other == self

    def describe(self) -> dict:
        return {"superellipse": {"center": list(self.center), "semi_axes": list(self.semi_axes)}}


# -- an ESC loop: the paper's with its gain scaled ------------------------------------------------------


@dataclasses.dataclass
class ScaledGain:
    """The paper's loop with the integrator's gain C multiplied by ``factor``."""

    name = "scaled_gain"
    discrete = False
    normalized = False
    factor: float = 2.0

    def problems(self):
        return [] if self.factor > 0 else [("factor", "must be positive")]


def _scaled_gain(esc, start, max_speed):
    return HighPassFilter(esc.h), DemodulatorIntegrator(esc.omega, esc.alpha, esc.C * esc.loop.factor, tuple(start),
                                                        max_speed, phase=esc.demodulation_phase)


# -- a demodulation: half the filter's lead compensated ------------------------------------------------


@dataclasses.dataclass
class HalfCompensated:
    """Demodulation with z(omega t + atan(h/omega) / 2)."""

    name = "half_compensated"

    def phase(self, omega: float, h: float) -> float:
        return 0.5 * math.atan2(h, omega)


# -- a robot: a point whose velocity follows its command through a first-order lag ---------------------


@TemplateSystem.define("LaggedPoint_")
def LaggedPoint_(T):
    class Impl(LeafSystem_[T]):
        """q' = v, v' = (u - v) / tau.  Ports: input ``velocity`` (2, u); output ``q`` (2)."""

        def _construct(self, q0=(0.0, 0.0), v0=(0.0, 0.0), tau=0.01, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._args = (tuple(map(float, q0)), tuple(map(float, v0)), float(tau))
            self.DeclareContinuousState(basic_vector(T, [*self._args[0], *self._args[1]]))
            self.DeclareVectorInputPort("velocity", 2)
            self.DeclareVectorOutputPort("q", 2, self._q, prerequisites_of_calc={self.all_state_ticket()})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        def DoCalcTimeDerivatives(self, context, derivatives):
            x = context.get_continuous_state_vector()
            u = self.get_input_port(0).Eval(context)
            tau = self._args[2]
            derivatives.get_mutable_vector().SetFromVector(
                [x[2], x[3], (u[0] - x[2]) / tau, (u[1] - x[3]) / tau])

        def _q(self, context, output):
            x = context.get_continuous_state_vector()
            output.SetFromVector([x[0], x[1]])

    return Impl


@dataclasses.dataclass
class Lagged:
    """A point robot whose velocity lags its command by ``tau`` [s]."""

    name = "lagged"
    footprint = Point()
    anti_windup = False
    tau: float = 0.01
    v0: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0])  # v(0)

    def geometry(self):
        return None

    def problems(self):
        return [] if self.tau > 0 else [("tau", "must be positive")]


def _add_lagged(builder, robot, integrator, q0, prefix):
    plant = builder.AddNamedSystem(prefix + "lagged_point", LaggedPoint_[None](q0, robot.v0, robot.tau))
    builder.Connect(integrator.GetOutputPort(Port.REFERENCE_VELOCITY), plant.GetInputPort(Port.VELOCITY))
    return robots.Plant(plant, plant.GetOutputPort(Port.Q))


def _lagged_motion(robot, esc, probe_loop, prefix=""):
    return robots.Motion(prefix + "lagged_point")


# -- registration, undone after the module ---------------------------------------------------------------


@contextlib.contextmanager
def _restored():
    fields = [(owner, name) for owners in registry.KINDS.values() for owner, name in owners]
    saved = [(owner, name, owner.__dataclass_fields__[name].type, owner.__annotations__.get(name))
             for owner, name in fields]
    tables = [dict(t) for t in (loops.LOOP_BUILDERS, robots.ROBOT_BUILDERS, robots.MOTIONS)]
    try:
        yield
    finally:
        for owner, name, tp, ann in saved:
            owner.__dataclass_fields__[name].type = tp
            owner.__annotations__[name] = ann
        for table, old in zip((loops.LOOP_BUILDERS, robots.ROBOT_BUILDERS, robots.MOTIONS), tables):
            table.clear()
            table.update(old)


@pytest.fixture(scope="module", autouse=True)
def registered():
    with _restored():
        registry.register_variant("obstacle", Superellipse)
        registry.register_variant("demodulation", HalfCompensated)
        loops.register_loop(ScaledGain, loops.LoopBuilder(_scaled_gain))
        robots.register_robot(Lagged, _add_lagged, _lagged_motion)
        yield


BASE = """
name: variants
world:
  workspace: {center: [0.0, 0.0], radius: 3.0}
  obstacles:
%s
source: {position: [0.0, 0.0], q: [1.0, 1.0]}
navigation: {k: 6.0, inflation: 0.0}
start: [0.0, 2.5]
duration: 3.0
"""


def _scenario(obstacles="    - !Disc {center: [-0.2, 1.2], radius: 0.25}", extra="", start=(1.6, 0.0)):
    """The test world; by default from (1.6, 0), where phi is steep enough to move 0.18 m in 3 s."""
    return dataclasses.replace(parse_scenario(BASE % obstacles + extra, "variants.yaml"), start=list(start))


def _both(sc, duration):
    sc = dataclasses.replace(sc, simulator=TIGHT)
    fast, modular = simulate(sc, duration), simulate(sc, duration, implementation="modular")
    assert fast.summary["run"]["implementation"] == "fast" and "fallback" not in fast.summary["run"]
    n = min(len(fast.t), len(modular.t))
    assert np.abs(fast.p_hat[:n] - modular.p_hat[:n]).max() < 1e-6
    assert np.abs(fast.q[:n] - modular.q[:n]).max() < 1e-6
    return fast, modular


def test_the_tags_load_and_an_unknown_one_still_names_them_all():
    assert type(_scenario("    - !Superellipse {center: [1.2, 0.0], semi_axes: [0.4, 0.3]}").world.obstacles[0]) \
        is Superellipse
    assert registry.variants("robot")[-1] is Lagged and registry.variants("loop")[-1] is ScaledGain
    with pytest.raises(ScenarioError, match=r"unknown type !Capsule; one of !Disc, !Ellipse, !Sphere, !Ellipsoid, !Superellipse"):
        _scenario("    - !Capsule {center: [0.2, 0.0]}")
    with pytest.raises(TypeError, match="registered already"):
        registry.register_variant("obstacle", dataclasses.dataclass(type("Disc", (), {})))


@pytest.mark.slow
def test_a_shape_with_no_quadric_form_runs_compiled_known_and_discovered():
    """A known superellipse on the way, and an unknown one found by proximity: the compiled path evaluates
    the shape's own beta (phi on the logged path is the closed form with it), discovers it when the modular
    Diagram's witness does, and agrees with it to 1e-6 m."""
    world = ("    - !Superellipse {center: [-0.2, 1.2], semi_axes: [0.35, 0.2]}\n"
             "    - !Superellipse {center: [0.8, 2.2], semi_axes: [0.3, 0.25], known: false}")
    # the probe's dither circle comes within 0.462 m of the unknown one, q(0) is 0.515 m from it
    sc = _scenario(world, "detection: !Proximity {range: 0.49}\n", start=(0.0, 2.5))
    fast, modular = _both(sc, 3.0)
    assert fast.summary["map"]["discoveries"] and \
        abs(fast.summary["map"]["discoveries"][0]["time_s"] - modular.summary["map"]["discoveries"][0]["time_s"]) < 1e-6
    # phi at the logged probe positions: the closed form with the known superellipse, and after the
    # discovery with both (the sample at the discovery itself left out: the log sees either side)
    t_found = fast.summary["map"]["discoveries"][0]["time_s"]
    x, y = fast.q.T
    f0 = x * x + y * y
    beta = (9.0 - x * x - y * y) * sc.world.obstacles[0].beta(x, y)
    beta = np.where(fast.t > t_found, beta * sc.world.obstacles[1].beta(x, y), beta)
    away = np.abs(fast.t - t_found) > 1e-3
    assert np.abs(fast.phi[away] - f0[away] / (f0[away] ** 6 + beta[away]) ** (1 / 6)).max() < 1e-12
    assert fast.summary["min_clearance_m"] > 0.0


@pytest.mark.slow
def test_a_loop_variant_scales_the_averaged_rate():
    """Twice the gain: the centre's early displacement doubles (the averaged field is linear in C)."""
    paper = _both(_scenario(), 1.0)[0]
    scaled = _both(_scenario(extra="esc: {loop: !ScaledGain {factor: 2.0}}\n"), 1.0)[0]
    i = np.searchsorted(paper.t, 0.5)
    ratio = np.hypot(*(scaled.p_hat[i] - scaled.p_hat[0])) / np.hypot(*(paper.p_hat[i] - paper.p_hat[0]))
    assert ratio == pytest.approx(2.0, rel=0.1)


@pytest.mark.slow
def test_a_demodulation_variant_turns_the_averaged_field_by_its_phase():
    """The averaged model with the variant's phase follows the loop to O(epsilon); the in-phase loop's
    averaged field is turned by the other half of the filter's lead."""
    sc = dataclasses.replace(_scenario(extra="esc: {demodulation: !HalfCompensated {}}\n"), simulator=TIGHT)
    side = simulate_side_by_side(sc, 3.0)
    assert side.summary["run"]["implementation"] == "fast"
    assert side.summary["averaged_model"]["max_deviation_m"] < 0.01
    paper = simulate(dataclasses.replace(_scenario(), simulator=TIGHT), 3.0)
    assert np.hypot(*(paper.p_hat[-1] - side.p_hat[-1])) > 1e-3  # the phase did change the loop


@pytest.mark.slow
def test_a_robot_variant_lags_its_dither_by_its_time_constant():
    """A first-order velocity lag tau attenuates the dither circle the point draws about p_hat to
    alpha / sqrt(1 + (omega tau)^2), and the compiled path (the plant a group of its own) agrees with the
    modular Diagram."""
    # v(0): the dither's own velocity at t = 0, alpha omega (1, 0) for z = (sin, -cos), so no transient
    sc = _scenario(extra="robot: !Lagged {tau: 0.01, v0: [2.8, 0.0]}\n")
    fast, _ = _both(sc, 3.0)
    t = fast.t[fast.t > 1.0]
    d = (fast.q - fast.p_hat)[fast.t > 1.0]
    # each component: an offset (the lag's transient, integrated), a drift, and the dither at omega
    basis = np.column_stack([np.ones_like(t), t, np.sin(40.0 * t), np.cos(40.0 * t)])
    amplitude = [np.hypot(*np.linalg.lstsq(basis, d[:, i], rcond=None)[0][2:]) for i in range(2)]
    expected = 0.07 / math.sqrt(1 + (40.0 * 0.01) ** 2)  # 7 % below the particle's alpha
    assert amplitude == pytest.approx([expected, expected], rel=2e-3)
