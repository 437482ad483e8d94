"""Simulate a scenario and summarise the run.

``simulate(scenario)`` runs the loop with the scenario's SimulatorConfig and returns a Result: the logged
arrays (t, q, p_hat, phi, e, the source position) and a summary (``result.summarize``).

Three implementations of the same model, all built from the same LeafSystems:

* ``"fast"`` (default): the modular Diagram's LeafSystems compiled group by group into C++
  SymbolicVectorSystems (``wiring.compiled_loop``) and run by the event-driven runner (``event_run``):
  C++ between events, the map updates, lidar scans and the collision check in Python at the events, the
  log interpolated between the recorded steps. The sampled ESC on the particle compiles to discrete
  stages instead (``fast_path``), with an online map it runs modular;
* ``"compiled"``: the whole Diagram compiled into one SymbolicVectorSystem (known maps, the particle);
* ``"modular"``: the Diagram of Python LeafSystems with loggers, witness functions for the discoveries
  and a CollisionMonitor.

They integrate the same equations from the same initial state. A compiled run that fails or yields
non-finite values (and a whole-Diagram compiled run that touches an obstacle: it has no collision check)
is run again on the modular path. ``simulate_side_by_side`` adds the averaged model to the same Diagram.
"""

from __future__ import annotations

import time
from typing import Callable

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorStatus
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from ..config.validation import ensure_valid
from ..wiring.compiled import compile_diagram
from ..wiring.diagrams import (
    build_continuous_and_discrete,
    build_diagram,
    build_side_by_side,
    variants_continuous_and_discrete,
)
from ..wiring.names import Port
from ..wiring.stages import Layout
from ..model.map_slots import SlotOverflow
from ..wiring.compiled_loop import can_compile
from .event_run import chunk_ends, run_compiled_loop
from .fast_path import fast_diagram, fast_signals
from .reach_watch import ReachWatch
from .result import Result, summarize

__all__ = ["IMPLEMENTATIONS", "Result", "implementation_for", "simulate", "simulate_continuous_and_discrete",
           "simulate_side_by_side"]

IMPLEMENTATIONS = ("fast", "compiled", "modular")




def _run(simulator, duration: float, progress: Callable[[float], None] | None, watch=None):
    """Advance to ``duration`` in chunks; the stop record if a monitor ended the run (None otherwise, also
    when ``watch``, a ReachWatch, found the goal reached)."""
    # The Context's accuracy also sets the witness isolation window (accuracy x 1 s): with the default
    # 1e-7, an event such as a proximity discovery is placed within 1e-7 s of its crossing.
    config_accuracy = simulator.get_integrator().get_target_accuracy()
    if config_accuracy > 0:
        simulator.get_mutable_context().SetAccuracy(config_accuracy)
    simulator.Initialize()
    for t in chunk_ends(duration):
        status = simulator.AdvanceTo(t)
        if status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition:
            return {"time_s": float(status.return_time()), "message": status.FormatMessage()}
        if progress:
            progress(t / duration)
        if watch is not None and watch(t):
            return None
    return None


def _watch(scenario, read):
    return ReachWatch(scenario, read) if scenario.stop_when_reached else None


def _run_modular(build, scenario, duration, progress):
    built = build(scenario, with_loggers=True, with_monitor=True)
    simulator = Simulator(built.diagram)
    ApplySimulatorConfig(scenario.simulator, simulator)
    if scenario.source.noise_std > 0:  # the noise's seed lives in the Context
        built.diagram.SetRandomContext(simulator.get_mutable_context(), RandomGenerator(scenario.source.noise_seed))
    p_log = built.loggers[Port.P_HAT]
    watch = _watch(scenario, lambda: _log_arrays(p_log, simulator.get_context()))
    stop = _run(simulator, duration, progress, watch)
    if stop is not None:  # log the state at the stop itself, the touching point
        built.diagram.ForcedPublish(simulator.get_context())
    logs = {n: lg.FindLog(simulator.get_context()) for n, lg in built.loggers.items()}
    signals = {n: log.data().T for n, log in logs.items()}
    if built.loop.detector is not None:
        detector = built.loop.detector
        signals["map_state"] = detector.map_state(detector.GetMyContextFromRoot(simulator.get_context()))
    if stop is not None:
        signals["stop"] = stop
    signals["watch"] = watch
    return simulator, logs[Port.P_HAT].sample_times(), signals


def _log_arrays(logger, context, columns=slice(None)):
    log = logger.FindLog(context)
    return log.sample_times(), log.data().T[:, columns]


def _run_compiled(build, scenario, duration, progress):
    if scenario.esc.is_discrete:
        raise ValueError("the 'compiled' path is for the continuous ESC; use 'fast' or 'modular'")
    built = build(scenario, with_loggers=False)
    ports = built.signals()
    layout = Layout(tuple((name, port.size()) for name, port in ports.items()))
    names = [(port.get_system().get_name(), port.get_name()) for port in ports.values()]
    system, x0 = compile_diagram(built.diagram, names)
    builder = DiagramBuilder()
    builder.AddSystem(system)
    logger = LogVectorOutput(system.get_output_port(), builder, scenario.log_period)
    simulator = Simulator(builder.Build())
    simulator.get_mutable_context().SetContinuousState(x0)
    ApplySimulatorConfig(scenario.simulator, simulator)
    watch = _watch(scenario, lambda: _log_arrays(logger, simulator.get_context(), layout.slice(Port.P_HAT)))
    _run(simulator, duration, progress, watch)
    log = logger.FindLog(simulator.get_context())
    return simulator, log.sample_times(), layout.split(log.data().T) | {"watch": watch}


def _run_fast(build, scenario, duration, progress):
    if can_compile(scenario) is None:
        simulator, t, signals, work = run_compiled_loop(scenario, duration, progress,
                                                       (lambda read: _watch(scenario, read)))
        signals["work"] = work
        signals["collisions_checked"] = True  # the runner stops at the first touch itself
        return simulator, t, signals
    loop = fast_diagram(scenario)
    simulator = Simulator(loop.diagram, loop.context)
    ApplySimulatorConfig(scenario.simulator, simulator)
    watch = _watch(scenario, lambda: _log_arrays(loop.controller_log, simulator.get_context(),
                                                  loop.layout.slice(Port.P_HAT)))
    _run(simulator, duration, progress, watch)
    t, signals = fast_signals(loop, scenario, simulator.get_context())
    return simulator, t, signals | {"watch": watch}


RUNNERS = {"fast": _run_fast, "compiled": _run_compiled, "modular": _run_modular}


def _path_for(scenario, implementation: str) -> str:
    """The implementation that can run ``scenario``: the fast path compiles every loop but the sampled
    ESC on the particle with an online map; the whole-Diagram compilation needs a known map, the
    particle and no measurement noise. Everything else runs modular."""
    if implementation not in IMPLEMENTATIONS:
        raise ValueError(f"implementation must be one of {IMPLEMENTATIONS}, got {implementation!r}")
    if implementation == "fast":
        return "fast" if can_compile(scenario) is None or not (scenario.has_online_map or scenario.is_wheeled) \
            else "modular"
    if implementation == "compiled" and scenario.esc.is_discrete:
        raise ValueError("the 'compiled' path is for the continuous ESC; use 'fast' or 'modular'")
    if implementation == "compiled" and (scenario.has_online_map or scenario.is_wheeled or scenario.source.noise_std > 0):
        return "modular"
    return implementation


def implementation_for(scenario, implementation: str) -> str:
    """The implementation that will run ``scenario`` when ``implementation`` is asked for (before any
    fallback)."""
    return _path_for(scenario, implementation)


def run_diagram(build, scenario, duration: float, implementation: str = "compiled", progress=None):
    """Simulate ``build(scenario, ...)`` on an implementation; returns (t, {signal: array}, stats)."""
    if not duration > 0:
        raise ValueError(f"duration must be positive, got {duration}")
    implementation = _path_for(scenario, implementation)
    wall0 = time.perf_counter()
    simulator, t, signals = RUNNERS[implementation](build, scenario, duration, progress)
    integrator = simulator.get_integrator()
    steps, derivatives = signals.pop("work", (integrator.get_num_steps_taken(), integrator.get_num_derivative_evaluations()))
    stats = {
        "implementation": implementation,
        "duration_s": duration,
        "integration_scheme": scenario.simulator.integration_scheme,
        "accuracy": scenario.simulator.accuracy,
        "max_step_size": scenario.simulator.max_step_size,
        "steps": int(steps),
        "derivative_evaluations": int(derivatives),
        "wall_time_s": round(time.perf_counter() - wall0, 4),
    }
    if "recompiled" in signals:
        stats["recompiled"] = signals.pop("recompiled")
    return np.asarray(t), signals, stats


def _result(scenario, t, signals, stats) -> Result:
    field = scenario.make_source_field()
    sx, sy = field.source_position(np.asarray(t, dtype=float))
    source = np.column_stack([np.broadcast_to(sx, t.shape), np.broadcast_to(sy, t.shape)])
    result = Result(
        scenario=scenario, t=t, q=signals[Port.Q], p_hat=signals[Port.P_HAT], phi=signals[Port.PHI][:, 0],
        e=signals[Port.E][:, 0], source=source, summary={}, p_av=signals.get(Port.P_AV),
        pose=signals.get(Port.POSE), wheel_speeds=signals.get(Port.WHEEL_SPEEDS),
        map_state=signals.get("map_state"), stop=signals.get("stop"),
    )
    result.summary = summarize(result)
    watch = signals.get("watch")
    result.summary["stopped_when_reached_s"] = None if watch is None else watch.stopped_at
    result.summary["run"] = stats
    return result


def _unsafe(scenario, signals) -> str | None:
    """Why a compiled run cannot stand: non-finite values, or (for a path without a collision check of
    its own) a collision."""
    for name in (Port.Q, Port.P_HAT, Port.PHI, Port.E):
        if not np.all(np.isfinite(signals[name])):
            return f"non-finite {name}"
    if signals.get("collisions_checked"):
        return None
    q = signals[Port.Q]
    if np.min(scenario.make_world().clearance(q[:, 0], q[:, 1])) <= 0:
        return "the robot touched an obstacle or the wall"
    return None


def _simulate_with_fallback(build, scenario, duration, implementation, progress) -> Result:
    reason = None
    if _path_for(scenario, implementation) != "modular":
        try:
            t, signals, stats = run_diagram(build, scenario, duration, implementation, progress)
            reason = _unsafe(scenario, signals)
        except SlotOverflow as err:
            reason = f"the map outgrew its compiled slots ({err})"
        except (RuntimeError, ValueError, NotImplementedError) as err:  # the integrator, or a compiled form
            reason = f"{type(err).__name__}: {(str(err).splitlines() or [''])[0][:100]}"
        if reason is None:
            return _result(scenario, t, signals, stats)
    t, signals, stats = run_diagram(build, scenario, duration, "modular", progress)
    if reason is not None:
        stats["fallback"] = f"{implementation} path rerun on the modular path: {reason}"
    return _result(scenario, t, signals, stats)


def simulate(scenario, duration: float | None = None, implementation: str = "fast",
             progress: Callable[[float], None] | None = None) -> Result:
    """Run ``scenario`` and summarise it.

    Args:
        scenario: a Scenario (validated here unless it was already, unchanged).
        duration: simulated seconds (default: ``scenario.duration``).
        implementation: "fast", "compiled" or "modular" (see the module docstring).
        progress: called with the fraction done, every 0.5 s of simulated time.
    Returns:
        The Result, its ``summary`` filled in.
    """
    ensure_valid(scenario)
    duration = scenario.duration if duration is None else float(duration)
    return _simulate_with_fallback(build_diagram, scenario, duration, implementation, progress)


def simulate_side_by_side(scenario, duration: float | None = None, implementation: str = "fast",
                          progress: Callable[[float], None] | None = None) -> Result:
    """The ESC loop and the averaged model in one Diagram, from the same start.

    The Result carries p_av, the deviation |p_hat - p_av|(t), and its maximum in the summary. The fast
    path has no averaged model: "fast" runs the monolithic compiled Diagram (the modular one for the
    sampled ESC).

    Args:
        scenario, duration, implementation, progress: as ``simulate``.
    Returns:
        The Result, with ``p_av`` and ``summary["averaged_model"]``.
    """
    ensure_valid(scenario)
    if implementation == "fast":
        implementation = "modular" if scenario.esc.is_discrete else "compiled"
    duration = scenario.duration if duration is None else float(duration)
    return _simulate_with_fallback(build_side_by_side, scenario, duration, implementation, progress)


def simulate_continuous_and_discrete(scenario, sample_ratio: float = 10.0,
                                     duration: float | None = None) -> tuple[Result, Result]:
    """Both loops in one Diagram (``build_continuous_and_discrete``), simulated together on the modular path.

    Returns:
        (continuous Result, sampled Result), each with its own summary.
    """
    ensure_valid(scenario)
    duration = scenario.duration if duration is None else float(duration)
    built = build_continuous_and_discrete(scenario, sample_ratio)
    simulator = Simulator(built.diagram)
    ApplySimulatorConfig(scenario.simulator, simulator)
    wall0 = time.perf_counter()
    _run(simulator, duration, None)
    wall = time.perf_counter() - wall0
    out = []
    for prefix, sc in variants_continuous_and_discrete(scenario, sample_ratio).items():
        logs = {n: lg.FindLog(simulator.get_context()) for n, lg in built.loggers[prefix].items()}
        signals = {n: log.data().T for n, log in logs.items()}
        stats = {"implementation": "modular (both loops in one Diagram)", "duration_s": duration,
                 "wall_time_s": round(wall, 4)}
        out.append(_result(sc, np.asarray(logs[Port.P_HAT].sample_times()), signals, stats))
    return out[0], out[1]
