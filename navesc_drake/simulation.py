"""Simulate a scenario and summarise the run.

``simulate(scenario)`` runs the loop with the scenario's SimulatorConfig and returns a Result: the logged
arrays (t, q, p_hat, phi, e, the source position) and a summary (reached, final error, time to reach,
minimum clearance to the real obstacles and to the wall over the whole run, collided, epsilon, the
theorem's assumptions, and for a moving source the tracking error over time).

Three implementations of the same model, all built from the same LeafSystems:

* ``"fast"`` (default): the probe loop (for the velocity-actuated particle, q = p_hat + alpha z exactly)
  compiled in two C++ SymbolicVectorSystems, the measurement (phi, evaluated once per step) and the
  controller (filter and integrator); the discretised ESC compiles to one discrete SymbolicVectorSystem;
  measurement noise stays Drake's RandomSource beside them (its samples appended to the measurement's input);
  online maps and wheeled robots run modular;
* ``"compiled"``: the whole modular Diagram, plant included, compiled into one SymbolicVectorSystem;
* ``"modular"``: the Diagram of five Python LeafSystems with loggers (``builder.build_diagram``).

They integrate the same equations from the same initial state (tests hold them to 1e-6 m).
``simulate_side_by_side`` adds the averaged model to the same Diagram.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Callable

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorStatus
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, Multiplexer, VectorLogSink

from .builder import (
    add_noise_source,
    build_diagram,
    build_probe_loop,
    build_side_by_side,
    build_stages,
    loggers,
    signal_ports,
)
from .compiled import compile_diagram, symbolic_system
from .log_barrier import DELTA
from .scenario import Scenario

IMPLEMENTATIONS = ("fast", "compiled", "modular")


@dataclasses.dataclass
class Result:
    """One run: arrays sampled every ``scenario.log_period`` seconds, and the summary."""

    scenario: Scenario
    t: np.ndarray  # (N,)
    q: np.ndarray  # (N, 2) robot (probe) position
    p_hat: np.ndarray  # (N, 2) ESC centre
    phi: np.ndarray  # (N,) measured navigation function
    e: np.ndarray  # (N,) high-passed measurement
    source: np.ndarray  # (N, 2) source position p_s(t)
    summary: dict
    p_av: np.ndarray | None = None  # (N, 2) averaged model, from simulate_side_by_side
    pose: np.ndarray | None = None  # (N, 3) a wheeled robot's pose (x, y, theta)
    wheel_speeds: np.ndarray | None = None  # (N, n) its wheel speeds [rad/s]
    map_state: object = None  # the ObstacleDetector's final MapState, for runs with an online map
    stop: dict | None = None  # set when the CollisionMonitor ended the run early

    @property
    def final_map(self):
        """The agent's obstacle map at the end of the run."""
        return self.map_state.map if self.map_state is not None else self.scenario.make_obstacle_map()

    @property
    def error(self) -> np.ndarray:
        """|p_hat - p_s(t)|, the distance from the ESC centre to the (current) source."""
        return np.hypot(*(self.p_hat - self.source).T)

    @property
    def deviation(self) -> np.ndarray | None:
        """|p_hat - p_av|(t), the distance between the ESC centre and the averaged model."""
        return None if self.p_av is None else np.hypot(*(self.p_hat - self.p_av).T)

    def columns(self) -> dict[str, np.ndarray]:
        cols = {
            "t": self.t,
            "x": self.q[:, 0],
            "y": self.q[:, 1],
            "px": self.p_hat[:, 0],
            "py": self.p_hat[:, 1],
            "phi": self.phi,
            "e": self.e,
            "sx": self.source[:, 0],
            "sy": self.source[:, 1],
            "error": self.error,
        }
        if self.p_av is not None:
            cols.update(px_av=self.p_av[:, 0], py_av=self.p_av[:, 1], deviation=self.deviation)
        if self.pose is not None:
            cols["heading"] = self.pose[:, 2]
            for i in range(self.wheel_speeds.shape[1]):
                cols[f"wheel_{i + 1}"] = self.wheel_speeds[:, i]
        return cols


def _run(simulator, duration: float, progress: Callable[[float], None] | None, chunks: int = 50):
    # The Context's accuracy also sets the witness isolation window (accuracy x 1 s): with the default
    # 1e-7, an event such as a proximity discovery is placed within 1e-7 s of its crossing.
    config_accuracy = simulator.get_integrator().get_target_accuracy()
    if config_accuracy > 0:
        simulator.get_mutable_context().SetAccuracy(config_accuracy)
    simulator.Initialize()
    for i in range(1, (chunks if progress else 1) + 1):
        status = simulator.AdvanceTo(duration * i / (chunks if progress else 1))
        if status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition:
            return {"time_s": float(status.return_time()), "message": status.FormatMessage()}
        if progress:
            progress(i / chunks)
    return None


def run_diagram(
    build: Callable[..., Diagram],
    scenario: Scenario,
    duration: float,
    implementation: str = "compiled",
    progress: Callable[[float], None] | None = None,
):
    """Simulate ``build(scenario, with_loggers=...)`` and return (t, {signal: (N, size) array}, stats)."""
    if implementation not in IMPLEMENTATIONS:
        raise ValueError(f"implementation must be one of {IMPLEMENTATIONS}, got {implementation!r}")
    if not duration > 0:
        raise ValueError(f"duration must be positive, got {duration}")
    if (scenario.has_online_map or scenario.is_wheeled) and implementation != "modular":
        # the online map is abstract state (no symbolic form); the fast path is the particle's probe loop
        implementation = "modular"
    if scenario.source.noise_std > 0 and implementation == "compiled":
        implementation = "modular"  # the noise's RandomSource has no symbolic form (the fast path keeps it aside)
    wall0 = time.perf_counter()
    map_state = None
    stop = None
    if implementation == "fast":
        simulator, t, signals = _run_fast(scenario, duration, progress)
    elif implementation == "modular":
        diagram = build(scenario, with_loggers=True, with_monitor=True)
        simulator = Simulator(diagram)
        ApplySimulatorConfig(scenario.simulator, simulator)
        if scenario.source.noise_std > 0:  # the noise's seed lives in the Context
            diagram.SetRandomContext(simulator.get_mutable_context(), RandomGenerator(scenario.source.noise_seed))
        stop = _run(simulator, duration, progress)
        if stop is not None:  # log the state at the stop itself, the touching point
            diagram.ForcedPublish(simulator.get_context())
        logs = {n: lg.FindLog(simulator.get_context()) for n, lg in loggers(diagram).items()}
        t = logs["p_hat"].sample_times()
        signals = {n: log.data().T for n, log in logs.items()}
        if scenario.has_online_map:
            detector = diagram.GetSubsystemByName("obstacle_detector")
            map_state = detector.map_state(detector.GetMyContextFromRoot(simulator.get_context()))
    else:
        if scenario.esc.is_discrete:
            raise ValueError("the 'compiled' path is for the continuous ESC; use 'fast' or 'modular'")
        loop = build(scenario, with_loggers=False)
        ports = signal_ports(loop)
        sizes = {
            n: loop.GetSubsystemByName(s).GetOutputPort(p).size() for n, (s, p) in ports.items()
        }
        system, x0 = compile_diagram(loop, list(ports.values()))
        builder = DiagramBuilder()
        builder.AddSystem(system)
        logger = LogVectorOutput(system.get_output_port(), builder, scenario.log_period)
        diagram = builder.Build()
        simulator = Simulator(diagram)
        simulator.get_mutable_context().SetContinuousState(x0)
        ApplySimulatorConfig(scenario.simulator, simulator)
        _run(simulator, duration, progress)
        log = logger.FindLog(simulator.get_context())
        t = log.sample_times()
        data = log.data().T
        signals, i = {}, 0
        for name in ports:
            signals[name] = data[:, i : i + sizes[name]]
            i += sizes[name]
    integrator = simulator.get_integrator()
    stats = {
        "implementation": implementation,
        "duration_s": duration,
        "integration_scheme": scenario.simulator.integration_scheme,
        "accuracy": scenario.simulator.accuracy,
        "max_step_size": scenario.simulator.max_step_size,
        "steps": int(integrator.get_num_steps_taken()),
        "derivative_evaluations": int(integrator.get_num_derivative_evaluations()),
        "wall_time_s": round(time.perf_counter() - wall0, 4),
    }
    if map_state is not None:
        signals["map_state"] = map_state
    if stop is not None:
        signals["stop"] = stop
    return np.asarray(t), signals, stats


@dataclasses.dataclass
class FastLoop:
    """The fast path's Diagram, a Context with its initial state, and its loggers (None when built
    without; the controller then outputs q alone): the controller's output [q, p_hat, eta] and the
    measurement's output y (phi, or psi for the normalized loop; e = y - eta)."""

    diagram: Diagram
    context: Context
    controller_log: VectorLogSink | None
    measurement_log: VectorLogSink | None
    controller: Diagram  # the controller stage's LeafSystems, which define the compiled equations

    def p_hat(self, context: Context) -> np.ndarray:
        """p_hat read from a Context of ``diagram``: the compiled state put back into the controller
        stage's own Diagram, whose DemodulatorIntegrator reads it out."""
        compiled = self.diagram.GetSubsystemByName("controller_compiled").GetMyContextFromRoot(context)
        stage = self.controller.CreateDefaultContext()
        if compiled.num_discrete_state_groups():  # one group compiled, one group per LeafSystem here
            x, i = compiled.get_discrete_state_vector().CopyToVector(), 0
            for g in range(stage.num_discrete_state_groups()):
                n = stage.get_discrete_state(g).size()
                stage.SetDiscreteState(g, x[i : i + n])
                i += n
        else:
            stage.SetContinuousState(compiled.get_continuous_state_vector().CopyToVector())
        stage.SetTime(context.get_time())
        esc = self.controller.GetSubsystemByName("demodulator_integrator")
        return esc.GetOutputPort("p_hat").Eval(esc.GetMyContextFromRoot(stage)).copy()


def fast_diagram(scenario: Scenario, logged: bool = True) -> FastLoop:
    """The fast path: the measurement and the controller stages (``build_stages``), each compiled into a
    SymbolicVectorSystem, in a loop. With ``logged`` the controller also outputs p_hat and eta and both
    stages' outputs are logged every ``scenario.log_period``; without, the Diagram holds only the two
    compiled stages (and the noise source), for runs that need only the final state (the benchmark)."""
    e = scenario.esc
    noisy = scenario.source.noise_std > 0
    probe = build_probe_loop(scenario)
    probe_context = probe.CreateDefaultContext()
    if noisy:  # the same seeded noise as the modular path, so that eta(0) = y(0) is its y(0)
        probe.SetRandomContext(probe_context, RandomGenerator(scenario.source.noise_seed))
    Simulator(probe, probe_context).Initialize()  # eta(0) = y(0)
    builder = DiagramBuilder()
    ports = [("demodulator_integrator", "reference")]
    if logged:
        ports += [("demodulator_integrator", "p_hat"), ("high_pass_filter", "eta")]
    measurement, controller = build_stages(scenario, logged=logged)
    controller_context = controller.CreateDefaultContext()
    for name in ("high_pass_filter", "demodulator_integrator"):
        source = probe.GetSubsystemByName(name).GetMyContextFromRoot(probe_context)
        target = controller.GetSubsystemByName(name).GetMyContextFromRoot(controller_context)
        if e.is_discrete:
            target.SetDiscreteState(source.get_discrete_state_vector().CopyToVector())
        else:
            target.SetContinuousState(source.get_continuous_state_vector().CopyToVector())
    ctrl, x0 = symbolic_system(controller, ports, controller_context, name="controller_compiled")
    width = ctrl.get_output_port().size()
    meas, _ = symbolic_system(
        measurement, name="measurement_compiled", input_size=width, stateless_period=e.sample_period
    )
    ctrl = builder.AddSystem(ctrl)
    meas = builder.AddSystem(meas)
    if noisy:  # the noise stays Drake's RandomSource; its samples join the controller's output
        mux = builder.AddNamedSystem("q_and_noise", Multiplexer([width, 1]))
        builder.Connect(ctrl.get_output_port(), mux.get_input_port(0))
        builder.Connect(add_noise_source(builder, scenario), mux.get_input_port(1))
        builder.Connect(mux.get_output_port(0), meas.get_input_port())
    else:
        builder.Connect(ctrl.get_output_port(), meas.get_input_port())
    builder.Connect(meas.get_output_port(), ctrl.get_input_port())
    controller_log = measurement_log = None
    if logged:
        controller_log = LogVectorOutput(ctrl.get_output_port(), builder, scenario.log_period)
        measurement_log = LogVectorOutput(meas.get_output_port(), builder, scenario.log_period)
    diagram = builder.Build()
    diagram.set_name(f"navesc_{scenario.name}_fast")
    context = diagram.CreateDefaultContext()
    if noisy:
        diagram.SetRandomContext(context, RandomGenerator(scenario.source.noise_seed))
    if e.is_discrete:
        ctrl.GetMyContextFromRoot(context).SetDiscreteState(x0)
    else:
        ctrl.GetMyContextFromRoot(context).SetContinuousState(x0)
    return FastLoop(diagram, context, controller_log, measurement_log, controller)


def _run_fast(scenario: Scenario, duration: float, progress):
    loop = fast_diagram(scenario)
    simulator = Simulator(loop.diagram, loop.context)
    ApplySimulatorConfig(scenario.simulator, simulator)
    _run(simulator, duration, progress)
    log = loop.controller_log.FindLog(simulator.get_context())
    data = log.data().T
    y = loop.measurement_log.FindLog(simulator.get_context()).data().T
    # phi from the filter's input: y itself, or phi = 1 + delta - exp(-psi) for the normalized loop
    phi = 1.0 + DELTA - np.exp(-y) if scenario.esc.is_normalized else y
    signals = {"q": data[:, 0:2], "p_hat": data[:, 2:4], "phi": phi, "e": y - data[:, 4:5]}
    return simulator, log.sample_times(), signals


def _result(scenario: Scenario, t, signals, stats) -> Result:
    field = scenario.make_source_field()
    sx, sy = field.source_position(np.asarray(t, dtype=float))
    source = np.column_stack([np.broadcast_to(sx, t.shape), np.broadcast_to(sy, t.shape)])
    result = Result(
        scenario=scenario,
        t=t,
        q=signals["q"],
        p_hat=signals["p_hat"],
        phi=signals["phi"][:, 0],
        e=signals["e"][:, 0],
        source=source,
        summary={},
        p_av=signals.get("p_av"),
        pose=signals.get("pose"),
        wheel_speeds=signals.get("wheel_speeds"),
        map_state=signals.get("map_state"),
        stop=signals.get("stop"),
    )
    result.summary = summarize(result)
    result.summary["run"] = stats
    return result


def simulate(
    scenario: Scenario,
    duration: float | None = None,
    implementation: str = "fast",
    progress: Callable[[float], None] | None = None,
) -> Result:
    """Run ``scenario`` for ``duration`` seconds (default: the scenario's) and summarise it."""
    scenario.validate()
    duration = scenario.duration if duration is None else float(duration)
    return _simulate_with_fallback(build_diagram, scenario, duration, implementation, progress)


def _unsafe(scenario: Scenario, signals) -> str | None:
    """Why a compiled run cannot stand (it has no collision monitor): a collision, or non-finite values."""
    for name in ("q", "p_hat", "phi", "e"):
        if not np.all(np.isfinite(signals[name])):
            return f"non-finite {name}"
    q = signals["q"]
    if np.min(scenario.make_world().clearance(q[:, 0], q[:, 1])) <= 0:
        return "the robot touched an obstacle or the wall"
    return None


def _simulate_with_fallback(build, scenario, duration, implementation, progress) -> Result:
    """Compiled paths carry no collision monitor: if such a run touches an obstacle, leaves the
    workspace or fails, it is run again on the modular path, whose CollisionMonitor stops it at the
    crossing time."""
    reason = None
    if implementation != "modular" and not (scenario.has_online_map or scenario.is_wheeled):
        try:
            t, signals, stats = run_diagram(build, scenario, duration, implementation, progress)
            reason = _unsafe(scenario, signals)
        except RuntimeError as err:
            reason = f"the integrator failed ({str(err).splitlines()[0][:80]})"
        if reason is None:
            return _result(scenario, t, signals, stats)
    t, signals, stats = run_diagram(build, scenario, duration, "modular", progress)
    if reason is not None:
        stats["fallback"] = f"{implementation} path rerun on the modular path: {reason}"
    return _result(scenario, t, signals, stats)


def simulate_side_by_side(
    scenario: Scenario,
    duration: float | None = None,
    implementation: str = "fast",
    progress: Callable[[float], None] | None = None,
) -> Result:
    """The ESC loop and the averaged model in one Diagram, from the same start. The Result carries p_av,
    the deviation |p_hat - p_av|(t), and its maximum in the summary. (The fast path has no averaged
    model: "fast" runs the monolithic compiled Diagram, or the modular one for the discretised ESC.)"""
    scenario.validate()
    if implementation == "fast":
        implementation = "modular" if scenario.esc.is_discrete else "compiled"
    duration = scenario.duration if duration is None else float(duration)
    return _simulate_with_fallback(build_side_by_side, scenario, duration, implementation, progress)


def time_to_reach(t: np.ndarray, error: np.ndarray, tolerance: float) -> float | None:
    """The first time after which the error stays within ``tolerance`` until the end (None if it does not end there)."""
    outside = np.nonzero(error > tolerance)[0]
    if len(outside) == 0:
        return float(t[0])
    last = outside[-1]
    return None if last == len(t) - 1 else float(t[last + 1])


def _map_summary(result: Result) -> dict:
    from .obstacle_detector import describe

    m = result.final_map
    out = {"k": float(m.k), "obstacles": [describe(o) for o in m.obstacles]}
    if result.map_state is not None:
        out["discoveries"] = [dict(r) for r in result.map_state.log]
        out["discovered_obstacles"] = [int(i) for i in result.map_state.discovered]
    return out


def summarize(result: Result) -> dict:
    """The run's summary (what ``summary.json`` holds)."""
    sc = result.scenario
    world = sc.make_world()
    err = result.error
    if result.pose is not None:  # a wheeled robot: its real footprint against the real obstacles
        fp = sc.make_footprint()
        x, y, th = result.pose.T
        shapes = fp.clearances(world, x, y, th)
        clearance = np.min(np.vstack(list(shapes.values())), axis=0)
        per_shape = {k: float(np.min(v)) for k, v in shapes.items()}
    else:
        clearance = world.clearance(result.q[:, 0], result.q[:, 1])
        per_shape = world.clearances(result.q[:, 0], result.q[:, 1])
    i_min = int(np.argmin(clearance))
    ttr = time_to_reach(result.t, err, sc.goal_tolerance)
    stop = result.stop
    status = "completed"
    if stop is not None:
        status = "left_workspace" if "wall" in stop["message"] else "collided"
    summary = {
        "scenario": sc.name,
        "status": status,
        "stop_time_s": None if stop is None else stop["time_s"],
        "stop_position": None if stop is None else [float(v) for v in result.q[-1]],
        "reached": bool(stop is None and err[-1] <= sc.goal_tolerance),
        "goal_tolerance_m": sc.goal_tolerance,
        "final_error_m": float(err[-1]),
        "time_to_reach_s": ttr,
        "min_clearance_m": float(clearance[i_min]),
        "min_clearance_time_s": float(result.t[i_min]),
        "min_clearance_by_shape_m": per_shape,
        "collided": bool(stop is not None or clearance[i_min] <= 0.0),
        "final_p_hat": [float(v) for v in result.p_hat[-1]],
        "final_q": [float(v) for v in result.q[-1]],
        "final_source": [float(v) for v in result.source[-1]],
        "epsilon": sc.epsilon,
        "theorem_assumptions": sc.assumption_report(),
        "map": _map_summary(result),
    }
    if result.wheel_speeds is not None:
        g = sc.make_geometry()
        vx, vy = g.world_velocity(result.wheel_speeds, result.pose[:, 2])
        w_max = float(np.max(np.abs(result.wheel_speeds)))
        v_norm = float(np.max(np.hypot(vx, vy)))
        v_axes = float(max(np.max(np.abs(vx)), np.max(np.abs(vy))))
        v_peak = v_norm if g.limit_kind == "norm" else v_axes
        summary["robot"] = {
            "model": sc.robot.model,
            "footprint": dataclasses.asdict(sc.robot.footprint),
            "max_wheel_speed_rad_s": w_max,
            "wheel_speed_limit_rad_s": g.max_wheel_speed,
            "max_speed_m_s": v_norm,
            "max_axis_speed_m_s": v_axes,
            "linear_limit_m_s": g.linear_limit,
            "linear_limit_kind": g.limit_kind,
            "limits_respected": bool(w_max <= g.max_wheel_speed * (1 + 1e-9) and v_peak <= g.linear_limit * (1 + 1e-6)),
            "anti_windup": sc.robot.anti_windup,
        }
    if result.p_av is not None:
        dev = result.deviation
        j = int(np.argmax(dev))
        summary["averaged_model"] = {
            "max_deviation_m": float(dev[j]),
            "max_deviation_time_s": float(result.t[j]),
            "final_p_av": [float(v) for v in result.p_av[-1]],
            "epsilon": sc.epsilon,
        }
    if not sc.make_source_field().is_static:
        every = max(1, int(round(1.0 / sc.log_period)))
        summary["tracking_error"] = {
            "t_s": [float(v) for v in result.t[::every]],
            "error_m": [float(v) for v in err[::every]],
        }
    return summary


def simulate_continuous_and_discrete(scenario: Scenario, sample_ratio: float = 10.0,
                                     duration: float | None = None) -> tuple[Result, Result]:
    """Both loops in one Diagram (``build_continuous_and_discrete``), simulated together on the modular
    path; returns (continuous Result, discretised Result), each with its own summary."""
    from .builder import build_continuous_and_discrete

    scenario.validate()
    duration = scenario.duration if duration is None else float(duration)
    diagram = build_continuous_and_discrete(scenario, sample_ratio)
    simulator = Simulator(diagram)
    ApplySimulatorConfig(scenario.simulator, simulator)
    wall0 = time.perf_counter()
    _run(simulator, duration, None)
    wall = time.perf_counter() - wall0
    out = []
    for prefix, ratio in (("continuous_", 0.0), ("discrete_", float(sample_ratio))):
        sc = dataclasses.replace(scenario, esc=dataclasses.replace(scenario.esc, sample_ratio=ratio))
        logs = {}
        for name in ("q", "p_hat", "phi", "e", "pose", "wheel_speeds"):
            try:
                logger = diagram.GetSubsystemByName(f"{prefix}{name}_logger")
            except RuntimeError:
                continue
            logs[name] = logger.FindLog(simulator.get_context())
        t = logs["p_hat"].sample_times()
        signals = {n: log.data().T for n, log in logs.items()}
        stats = {"implementation": "modular (both loops in one Diagram)", "duration_s": duration,
                 "wall_time_s": round(wall, 4)}
        out.append(_result(sc, np.asarray(t), signals, stats))
    return out[0], out[1]
