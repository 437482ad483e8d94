"""The whole closed loop in C++: the modular Diagram's LeafSystems compiled in groups
(``compiler.compile_groups``), the agent's map a parameter vector, for every robot and every map.

Groups (each one SymbolicVectorSystem):

* measurement: SourceSensor, the noise's Gain and Adder, NavigationFunction, LogBarrier (phi once per
  evaluation);
* the sensor models of ``source.sensor`` (sample-and-hold, quantisation, dropouts, latency): one discrete
  group at the chain's sample period, between the sensor's y and its transform;
* controller: HighPassFilter and the demodulator-integrator (continuous, or for the sampled ESC
  discrete); the velocity-actuated particle runs as the probe loop (it sits on its reference
  q = p_hat + alpha z exactly, so it adds no state);
* a wheeled robot: the TrackingController with the BaseCommand, and the WheeledPlant, each a group (every
  wheel's equation reads the body twist many times over).

The NavigationFunction's group is compiled with its map in fixed slots (``map_slots``): the
initial obstacles as constants, a quadric slot per obstacle the run is likely to add (``slots``), k and
the bumpless offset, read from the group's numeric parameters; ``set_map`` writes a new map into a
Context. The ObstacleDetector is left out (the runner applies its rules at the events), and so is any
logger: no step ends for a log time, no Python runs in a derivative evaluation. Measurement noise stays Drake's
RandomSource, and a discrete group's state is logged at its own period (where the simulator stops anyway).

``signals`` computes the logged signals afterwards from the sampled states, with every LeafSystem's own
output equations, vectorised.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.common import RandomDistribution, RandomGenerator
from pydrake.symbolic import Expression, Variable
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Context, Diagram
from pydrake.systems.primitives import RandomSource, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from ..model.detection import Proximity
from .map_slots import flag_parameters, map_parameters, symbolic_map
from .diagrams import build_diagram, build_probe_loop, build_side_by_side
from ..compiler.groups import CompiledGroups, compile_groups
from .names import System
from ..compiler.vectorize import vectorize

__all__ = ["CompiledLoop", "build_compiled_loop", "can_compile", "runs_probe_loop"]

DYNAMICS = "dynamics"  # the key of a leaf's state equations beside its output ports


def runs_probe_loop(scenario) -> bool:
    """Whether the compiled loop is the probe loop: a robot that sits on its reference q = p_hat + alpha z
    exactly (its spec's ``follows_reference``, the velocity-actuated particle's) under a continuous ESC
    adds no state. Under the sampled ESC its command is held between samples, and q' = u is a state of
    its own."""
    return bool(getattr(scenario.robot, "follows_reference", False)) and not scenario.esc.is_discrete


def can_compile(scenario) -> str | None:
    """Why ``scenario`` has no compiled loop (None if it has one): a shape the agent's map may hold whose
    beta does not evaluate on symbolic Expressions (the known obstacles, and those a proximity sensor
    adds, inflated; a lidar adds its own fits, discs and ellipses, spheres in space). The world's shapes are otherwise read
    in Python only (the collision check, the lidar's rays)."""
    shapes = list(scenario.make_obstacle_map().obstacles)
    if isinstance(scenario.detection, Proximity):  # it adds the true obstacles, inflated
        inflation = scenario.navigation.inflation
        shapes += [o.inflated(inflation) for o in scenario.make_world().obstacles if not o.known]
    p = [Expression(Variable(name)) for name in "xyz"[: len(scenario.world.workspace.center)]]
    for shape in shapes:
        try:
            values = [shape.beta(*p), *shape.grad_beta(*p)]
        except (TypeError, ValueError, AttributeError, RuntimeError) as err:
            return f"the {type(shape).__name__} shape's beta is not scalar-generic ({type(err).__name__}: {err})"
        if not all(isinstance(v, (Expression, Variable, float, int)) for v in values):
            return f"the {type(shape).__name__} shape's beta is not scalar-generic (it gave {type(values[0]).__name__})"
    return None


def _groups(built, names: set) -> list:
    """The groups, from the Built's handles: the measurement (phi once per evaluation), the controller
    (filter and integrator), the sensor models (one discrete group at the chain's sample period), the robot's tracking controller and base command (every wheel's equation
    reads the body twist many times over), its plant, and the averaged model."""
    measurement = [n for n in (System.SOURCE_SENSOR, System.NOISE_GAIN, System.NOISY_F0, System.NAVIGATION_FUNCTION,
                               System.LOG_BARRIER) if n in names]
    groups = [measurement, [built.loop.filter.get_name(), built.loop.esc.get_name()]]
    chain = sorted((n for n in names if n.startswith(System.SENSOR_MODEL)), key=lambda n: int(n.split("_")[2]))
    groups += [chain] if chain else []
    plant = built.loop.plant  # None in the probe loop
    if plant is not None:
        control = [s.get_name() for s in (plant.tracker, plant.command) if s is not None]
        groups += ([control] if control else []) + [[plant.plant.get_name()] + [s.get_name() for s in plant.extras]]
    averaged = [System.AVERAGED_PREFIX + n for n in (System.SOURCE_SENSOR, System.NAVIGATION_FUNCTION,
                                                     System.LOG_BARRIER, System.AVERAGED_MODEL)]
    averaged = [n for n in averaged if n in names]
    return groups + ([averaged] if averaged else [])


def _initialized_modular(scenario, averaged: bool = False):
    """The modular Diagram (for the velocity-actuated particle the probe loop: it sits on its reference
    q = p_hat + alpha z exactly; with ``averaged`` the averaged model beside it) and its Context after the
    initialization events (eta(0) = y(0), discoveries within range at t = 0), with the scenario's noise
    seed."""
    probe = runs_probe_loop(scenario)
    if averaged:
        built = build_side_by_side(scenario, with_loggers=False, with_plant=not probe)
    else:
        built = build_probe_loop(scenario) if probe else build_diagram(scenario, with_loggers=False)
    context = built.diagram.CreateDefaultContext()
    if scenario.source.noise_std > 0:
        built.diagram.SetRandomContext(context, RandomGenerator(scenario.source.noise_seed))
    Simulator(built.diagram, context).Initialize()
    return built, context


@dataclasses.dataclass
class CompiledLoop:
    """The compiled Diagram, a Context at t = 0 (map and initial state set), and what reads it."""

    diagram: Diagram
    context: Context
    compiled: CompiledGroups
    signal_ports: dict  # signal name -> (leaf name, output index)
    n_fixed: int
    n_slots: int
    initial_map_state: object  # MapState after the initialization events, or None for a fixed map
    rules: object  # the OnlineMap whose rules grow the map, or None
    noise_period: float = 0.0  # > 0 with measurement noise
    source_field: object = None  # the moving source whose p_s(t) a TrajectorySource computes, or None
    _vectorized: dict = dataclasses.field(default_factory=dict)

    @property
    def noise_log(self):
        """The VectorLogSink of the unit noise samples (at their own period), or None."""
        return self.compiled.replaced_logs.get(System.MEASUREMENT_NOISE)

    def set_map(self, context: Context, map_state, params=None) -> None:
        """Write the map of ``map_state`` (a MapState; or its ``map_parameters``, ``params``) into ``context``."""
        values = self.map_parameters(map_state) if params is None else params
        for system in self.compiled.parameter_systems(System.NAVIGATION_FUNCTION):
            system.GetMyMutableContextFromRoot(context).get_mutable_numeric_parameter(0).SetFromVector(values)

    def map_parameters(self, map_state) -> np.ndarray:
        """The NavigationFunction's parameter vector for ``map_state`` (empty for a fixed map): by
        proximity the flags of the slots (one per unknown obstacle), for the lidar every slot's numbers."""
        if self.initial_map_state is None:
            return np.zeros(0)
        if self.rules.is_proximity:
            return flag_parameters(map_state.map, [i in map_state.discovered for i in self.rules.unknown])
        return map_parameters(map_state.map, self.n_fixed, self.n_slots)

    def state_of(self, leaf: str, context: Context) -> np.ndarray:
        """The state of the LeafSystem ``leaf`` in a Context of the compiled Diagram (continuous, or a
        discrete group's held state)."""
        g, part = self.compiled.state_slice(leaf)
        if g is None:
            return context.get_continuous_state_vector().CopyToVector()[part]
        return self.compiled.built[g].hold.GetMyContextFromRoot(context).get_discrete_state_vector().CopyToVector()[part]

    # -- signals on a trajectory -------------------------------------------------------------------
    def _expressions(self, leaf: str, j) -> list:
        """Output ``j`` of ``leaf``, or its state equations for j = DYNAMICS (some of them for
        j = (DYNAMICS, rows))."""
        form = self.compiled.forms[leaf]
        if isinstance(j, tuple):
            return [form.dynamics[r] for r in j[1]]
        exprs = form.dynamics if j == DYNAMICS else form.outputs[j]
        if exprs is None:
            raise ValueError(f"{leaf} output {j} has no symbolic value")
        return exprs

    def _function(self, leaf: str, j):
        """(the vectorised expressions, the input ports they read) of output ``j`` of ``leaf``."""
        if (leaf, j) not in self._vectorized:
            form = self.compiled.forms[leaf]
            exprs = self._expressions(leaf, j)
            read = {v.get_id() for e in exprs for v in e.GetVariables()}
            used = {i for i, u in enumerate(form.inputs) if u is not None and any(v.get_id() in read for v in u)}
            self._vectorized[(leaf, j)] = (vectorize(exprs, [self.compiled.time, *form.variables()]), used)
        return self._vectorized[(leaf, j)]

    def columns_read(self, names) -> list:
        """The continuous state's columns that the signals ``names`` read, through every system between."""
        columns, seen = set(), set()

        def visit(leaf, j):
            form = self.compiled.forms.get(leaf)
            if (leaf, j) in seen or form is None:
                return
            seen.add((leaf, j))
            read = {v.get_id() for e in self._expressions(leaf, j) for v in e.GetVariables()}
            offset = self.compiled.continuous_offset.get(leaf)
            if offset is not None:
                columns.update(offset + i for i, v in enumerate(form.state) if v.get_id() in read)
            for i, u in enumerate(form.inputs):
                src = self.compiled.sources.get((leaf, i))
                if u is not None and src is not None and any(v.get_id() in read for v in u):
                    visit(*src)
        for name in names:
            visit(*self.signal_ports[name])
        return sorted(columns)

    def evaluate(self, names, t, states, params=None, replaced=None, derivatives: bool = False,
                 columns=None) -> dict:
        """{signal name: (m, size) array} for the signals ``names`` at the times ``t`` (m,), and with
        ``derivatives`` also {"derivatives": (m, n)}: the time derivatives of the continuous state (of its
        ``columns`` alone, NaN elsewhere, if given).

        ``states(leaf)`` returns a leaf's state samples (m, n); ``params`` the map parameters in force
        (m, P); ``replaced[leaf]`` the samples of a replaced system's output (the noise, p_s)."""
        cache: dict = {}

        def port(leaf, j):
            if (leaf, j) in cache:
                return cache[(leaf, j)]
            form = self.compiled.forms.get(leaf)
            if form is None:
                value = replaced[leaf]
            else:
                function, used = self._function(leaf, j)
                args = list(states(leaf).T) if form.state else []
                for i, u in enumerate(form.inputs):
                    if u is None:
                        continue
                    src = self.compiled.sources.get((leaf, i))
                    # an input the port does not read (a state-only output) is not evaluated: no loop
                    args += list(port(*src).T) if src is not None and i in used else [np.zeros_like(t)] * len(u)
                if form.parameter:
                    args += list(params.T)
                value = np.column_stack(function(t, *args))
            cache[(leaf, j)] = value
            return value

        out = {name: port(*self.signal_ports[name]) for name in names}
        if derivatives:
            n = self.diagram.num_continuous_states()
            F = np.zeros((len(t), n)) if columns is None else np.full((len(t), n), np.nan)
            wanted = None if columns is None else set(columns)
            for leaf, i in self.compiled.continuous_offset.items():
                size = len(self.compiled.forms[leaf].state)
                if not self.compiled.forms[leaf].dynamics:
                    F[:, i : i + size] = 0.0
                elif wanted is None:
                    F[:, i : i + size] = port(leaf, DYNAMICS)
                else:
                    rows = tuple(r for r in range(size) if i + r in wanted)
                    if rows:
                        F[:, [i + r for r in rows]] = port(leaf, (DYNAMICS, rows))
            out["derivatives"] = F
        return out


def _slot_count(rules, slots) -> int:
    if rules.is_proximity:
        return rules.max_entries
    return rules.likely_entries if slots is None else max(1, min(int(slots), rules.max_entries))


def build_compiled_loop(scenario, slots: int | None = None, averaged: bool = False) -> CompiledLoop:
    """The compiled loop of ``scenario`` (see ``can_compile``), ready to simulate from t = 0.

    Args:
        scenario: a validated Scenario.
        averaged: with the averaged model beside the loop (its own group; signal p_av).
        slots: for a lidar map, the slots for the obstacles a run may add (default: the detector's
            ``likely_entries``; between 1 and its ``max_entries``). A proximity map has one slot per
            unknown obstacle, each holding that obstacle's shape.
    Returns:
        The CompiledLoop.
    """
    reason = can_compile(scenario)
    if reason is not None:
        raise ValueError(f"no compiled loop for {scenario.name}: {reason}")
    modular, modular_context = _initialized_modular(scenario, averaged)
    detector = modular.loop.detector
    map_state = None if detector is None else detector.map_state(detector.GetMyContextFromRoot(modular_context))
    n_fixed = len(scenario.make_obstacle_map().obstacles)
    n_slots = 0 if detector is None else _slot_count(detector.rules, slots)
    names = {s.get_name() for s in modular.diagram.GetSystems()}
    parameters = {}
    if map_state is not None:
        rules = detector.rules
        shapes = [rules.mapped_shape(i) for i in rules.unknown] if rules.is_proximity else None

        def slot_parameters(sym, sym_context):
            m, p = symbolic_map(scenario.make_obstacle_map(), n_slots, shapes)
            sym.set_obstacle_map(sym_context, m)
            return p
        parameters[System.NAVIGATION_FUNCTION] = slot_parameters
    replace = {}
    if scenario.source.noise_std > 0:
        period = scenario.source.noise_period
        replace[System.MEASUREMENT_NOISE] = (lambda: RandomSource(RandomDistribution.kGaussian, 1, period), period)
    field = scenario.make_source_field()
    if System.SOURCE_TRAJECTORY in names:  # the polyline as Drake's first-order hold: a binary search
        times, points = field.breakpoints()
        replace[System.SOURCE_TRAJECTORY] = (
            lambda: TrajectorySource(PiecewisePolynomial.FirstOrderHold(times, points.T)), 0.0)
    compiled = compile_groups(modular.diagram, modular_context, _groups(modular, names), replace, parameters)
    diagram = compiled.diagram
    context = diagram.CreateDefaultContext()
    if scenario.source.noise_std > 0:
        diagram.SetRandomContext(context, RandomGenerator(scenario.source.noise_seed))
    context.SetContinuousState(compiled.x0)
    for g, x in compiled.discrete_x0.items():
        compiled.built[g].hold.GetMyMutableContextFromRoot(context).SetDiscreteState(x)
    ports = {name: (p.get_system().get_name(), int(p.get_index())) for name, p in modular.signals().items()}
    loop = CompiledLoop(diagram, context, compiled, ports, n_fixed, n_slots, map_state,
                        None if detector is None else detector.rules,
                        scenario.source.noise_period if scenario.source.noise_std > 0 else 0.0,
                        field if System.SOURCE_TRAJECTORY in names else None)
    if map_state is not None:
        loop.set_map(context, map_state)
    return loop
