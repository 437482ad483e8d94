"""Simulate a scenario and summarise the run.

``simulate(scenario)`` runs the loop with the scenario's SimulatorConfig and returns a Result: the logged
arrays (t, q, p_hat, phi, e, the source position) and a summary (``result.summarize``).

Two ways through the same LeafSystems:

* ``"fast"`` (default): the modular Diagram with its groups of LeafSystems replaced by their compiled
  form (``wiring.compiled_loop``: one C++ SymbolicVectorSystem per group, wired as the Diagram is), run
  by the event runner (``event_run``): C++ between events, the map's rules (discoveries, lidar scans, k)
  and the collision check in Python at the events, the log computed afterwards from the recorded steps;
* ``"modular"``: the Diagram of LeafSystems itself, with loggers and the ObstacleDetector's witnesses and
  events: the reference, what a user renders, rewires and debugs.

Which scenarios the compiled path takes is one table, ``CAPABILITIES``; a scenario it cannot take runs
modular and says why on stderr, once. Both paths integrate the same equations from the same initial
state, apply the same rule objects (``model.online_map``, ``model.k_policy``) and check collisions with
the same certified rule (``model.certified_clearance``: the exact clearance at the step ends and a bound
on its rate between them), on the runner's interpolant or on the integrator's steps (``dense_contact``),
so a thin obstacle crossed within one step is a collision on both, and the least clearance is that of
the continuous path. A compiled run that fails in the integrator, outgrows its map slots or yields
non-finite values is run again on the modular path, with a warning. ``simulate_side_by_side`` adds the
averaged model to the same Diagram (a group of its own on the compiled path).
"""

from __future__ import annotations

import sys
import time
from typing import Callable

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.systems.analysis import SimulatorStatus

from ..compiler.groups import continuous_offset
from ..config.validation import ensure_valid
from ..wiring.diagrams import (
    build_continuous_and_discrete,
    build_diagram,
    build_side_by_side,
    variants_continuous_and_discrete,
)
from ..wiring.esc_loop import initial_position
from ..wiring.names import Port
from ..wiring.map_slots import SlotOverflow
from ..wiring.compiled_loop import can_compile
from ..wiring.robots import motion
from .dense_contact import DenseContact, contact_stop
from .event_run import CLEARANCE_TOL_M, chunk_ends, configured_simulator, run_compiled_loop
from .reach_watch import ReachWatch
from .result import Result, summarize

__all__ = ["CAPABILITIES", "IMPLEMENTATIONS", "Result", "implementation_for", "simulate",
           "simulate_continuous_and_discrete", "simulate_side_by_side"]

IMPLEMENTATIONS = ("fast", "modular")

# The one table that decides the path: what the compiled path needs of a scenario, each a check that returns
# why the scenario fails it (None: it passes). Every robot (the unicycle included), ESC loop, demodulation, k policy, detection
# model, moving source, measurement noise and sensor chain (``source.sensor``, but not beside an online map)
# compiles; a shape compiles when its beta evaluates on
# symbolic Expressions (``can_compile``). Two loops in one Diagram (``simulate_continuous_and_discrete``)
# run modular.
def sensor_chain_without_online_map(scenario) -> str | None:
    """A sensor chain (``source.sensor``) compiles, but the runner's discoveries read the field's own f0 at
    the events, not the chain's held, rounded or delayed one: with an online map it runs modular."""
    if scenario.source.sensor and scenario.has_online_map:
        return ("its sensor chain (source.sensor) beside an online map: the compiled runner's discoveries "
                "would read the field's f0, not the chain's")
    return None


CAPABILITIES = {"fast": (can_compile, sensor_chain_without_online_map), "modular": ()}


def _run(simulator, duration: float, progress: Callable[[float], None] | None, watch=None, contact=None):
    """Advance ``simulator`` (a ``configured_simulator``) to ``duration`` in chunks; the stop record if a
    monitor ended the run (None otherwise, also when ``watch``, a ReachWatch, found the goal reached).
    ``contact``, a DenseContact, checks each chunk between its step ends and ends the run at a contact
    found there."""
    simulator.Initialize()
    if contact is not None:
        contact.start(simulator)
    for t in chunk_ends(duration):
        saved = simulator.get_context().Clone() if contact is not None else None
        status = simulator.AdvanceTo(t)
        stopped = status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition
        if contact is not None:
            found = contact.check(simulator, saved, float(status.return_time()) if stopped else None)
            if found is not None:
                return contact_stop(*found)
        if stopped:
            return {"time_s": float(status.return_time()), "message": status.FormatMessage()}
        if progress:
            progress(t / duration)
        if watch is not None and watch(t):
            return None
    return None


def _watch(scenario, read):
    return ReachWatch(scenario, read) if scenario.stop_when_reached else None


def _contact(scenario, diagram) -> DenseContact:
    """The certified collision check of a run of ``diagram`` (the modular Diagram)."""
    moving = motion(scenario.robot, scenario.esc, dimension=scenario.dimension)
    first = continuous_offset(diagram, moving.leaf)
    plant, n = diagram.GetSubsystemByName(moving.leaf), diagram.num_continuous_states()

    def derivative(context):  # the plant's own (the rest of the Diagram is Python: not needed)
        out = np.zeros(n)
        d = plant.EvalTimeDerivatives(plant.GetMyContextFromRoot(context)).CopyToVector()
        out[first : first + len(d)] = d
        return out
    return DenseContact(scenario, moving, first, derivative, initial_position(scenario))


def _run_modular(build, scenario, duration, progress):
    built = build(scenario, with_loggers=True, with_monitor=True)
    simulator = configured_simulator(scenario, built.diagram)
    if scenario.source.noise_std > 0:  # the noise's seed lives in the Context
        built.diagram.SetRandomContext(simulator.get_mutable_context(), RandomGenerator(scenario.source.noise_seed))
    def read():  # (t, p_hat) logged so far
        log = built.loggers[Port.P_HAT].FindLog(simulator.get_context())
        return log.sample_times(), log.data().T
    watch = _watch(scenario, read)
    contact = _contact(scenario, built.diagram)
    stop = _run(simulator, duration, progress, watch, contact)
    if stop is not None:  # log the state at the stop itself, the touching point
        built.diagram.ForcedPublish(simulator.get_context())
    logs = {n: lg.FindLog(simulator.get_context()) for n, lg in built.loggers.items()}
    t = logs[Port.P_HAT].sample_times()
    # a contact redo rewinds to a chunk start, which the loggers then sample again: each time once
    once = np.r_[np.diff(t) > 0, True] if len(t) else np.zeros(0, bool)
    signals = {n: log.data().T[once] for n, log in logs.items()}
    detector = built.loop.detector
    map_state = None if detector is None else detector.map_state(detector.GetMyContextFromRoot(simulator.get_context()))
    signals.update(map_state=map_state, stop=stop, watch=watch, clearance=contact.minimum(CLEARANCE_TOL_M))
    integrator = simulator.get_integrator()
    return simulator, t[once], signals, (integrator.get_num_steps_taken(), integrator.get_num_derivative_evaluations())


def _run_fast(build, scenario, duration, progress):
    return run_compiled_loop(scenario, duration, progress, (lambda read: _watch(scenario, read)),
                             averaged=build is build_side_by_side)


RUNNERS = {"fast": _run_fast, "modular": _run_modular}  # each: (simulator, t, signals, (steps, derivative evaluations))


_SAID: set = set()  # the reasons already given on stderr for a run off the compiled path


def implementation_for(scenario, implementation: str) -> str:
    """The implementation that runs ``scenario`` when ``implementation`` is asked for (before any
    fallback): the compiled path if the scenario passes its checks in ``CAPABILITIES`` (else modular,
    saying why on stderr, once)."""
    if implementation not in IMPLEMENTATIONS:
        raise ValueError(f"implementation must be one of {IMPLEMENTATIONS}, got {implementation!r}")
    for check in CAPABILITIES[implementation]:
        reason = check(scenario)
        if reason is not None:
            if reason not in _SAID:
                _SAID.add(reason)
                print(f"navesc: {scenario.name}: runs on the modular path: {reason}", file=sys.stderr)
            return "modular"
    return implementation


def run_diagram(build, scenario, duration: float, implementation: str = "fast", progress=None):
    """Simulate ``build(scenario, ...)`` on an implementation; returns (t, {signal: array}, stats)."""
    if not duration > 0:
        raise ValueError(f"duration must be positive, got {duration}")
    implementation = implementation_for(scenario, implementation)
    wall0 = time.perf_counter()
    _, t, signals, (steps, derivatives) = RUNNERS[implementation](build, scenario, duration, progress)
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
    source = np.column_stack([np.broadcast_to(c, t.shape) for c in field.source_position(np.asarray(t, dtype=float))])
    result = Result(
        scenario=scenario, t=t, q=signals[Port.Q], p_hat=signals[Port.P_HAT], phi=signals[Port.PHI][:, 0],
        e=signals[Port.E][:, 0], source=source, summary={}, p_av=signals.get(Port.P_AV),
        pose=signals.get(Port.POSE), wheel_speeds=signals.get(Port.WHEEL_SPEEDS),
        attitude=signals.get(Port.ATTITUDE),
        map_state=signals.get("map_state"), stop=signals.get("stop"), clearance=signals.get("clearance"),
    )
    result.summary = summarize(result)
    watch = signals.get("watch")
    result.summary["stopped_when_reached_s"] = None if watch is None else watch.stopped_at
    result.summary["run"] = stats
    return result


def _unsafe(signals) -> str | None:
    """Why a compiled run cannot stand: non-finite values (every path checks collisions itself)."""
    for name in (Port.Q, Port.P_HAT, Port.PHI, Port.E):
        if not np.all(np.isfinite(signals[name])):
            return f"non-finite {name}"
    return None


def _simulate_with_fallback(build, scenario, duration, implementation, progress) -> Result:
    """A compiled run of ``scenario`` (validated here; for ``duration`` s, None: its own), or (if it fails in
    the integrator, outgrows its map's slots or ends non-finite) the same run on the modular path, with a
    warning on stderr and the reason in the summary."""
    ensure_valid(scenario)
    duration = scenario.duration if duration is None else float(duration)
    reason = None
    if implementation_for(scenario, implementation) != "modular":
        try:
            t, signals, stats = run_diagram(build, scenario, duration, implementation, progress)
            reason = _unsafe(signals)
        except SlotOverflow as err:
            reason = f"the map outgrew its compiled slots ({err})"
        except RuntimeError as err:  # Drake's integrator (a step size below its minimum, a NaN)
            reason = f"{type(err).__name__}: {(str(err).splitlines() or [''])[0][:100]}"
        except ValueError as err:  # a compiled expression evaluated out of its domain (0 * inf: a NaN)
            if "numerical argument out of domain" not in str(err):
                raise
            reason = f"a compiled expression left its domain ({(str(err).splitlines() or [''])[0][:80]})"
        if reason is None:
            return _result(scenario, t, signals, stats)
        print(f"navesc: {scenario.name}: the {implementation} path failed ({reason}); running it on the modular "
              "path", file=sys.stderr)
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
        implementation: "fast" or "modular" (see the module docstring).
        progress: called with the fraction done, every 0.5 s of simulated time.
    Returns:
        The Result, its ``summary`` filled in.
    """
    return _simulate_with_fallback(build_diagram, scenario, duration, implementation, progress)


def simulate_side_by_side(scenario, duration: float | None = None, implementation: str = "fast",
                          progress: Callable[[float], None] | None = None) -> Result:
    """The ESC loop and the averaged model in one Diagram, from the same start.

    The Result carries p_av, the deviation |p_hat - p_av|(t), and its maximum in the summary. On the
    compiled path the averaged model is a group of its own beside the loop's.

    Args:
        scenario, duration, implementation, progress: as ``simulate``.
    Returns:
        The Result, with ``p_av`` and ``summary["averaged_model"]``.
    """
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
    simulator = configured_simulator(scenario, built.diagram)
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
