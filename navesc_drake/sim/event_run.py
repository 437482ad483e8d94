"""The compiled loop's run: C++ between events, Python at them and a monitor recording each step, logs
from the recorded steps.

The simulator advances chunk by chunk (every multiple of 0.5 s, as the modular path does), its step ends
recorded (``trajectory``). After each chunk the runner looks at every step end for the first event of the
chunk:

* a proximity discovery: some margin m_i(q) = d_i(q) - range of an undiscovered obstacle turns
  non-positive (``OnlineMap.margins``);
* a collision: the footprint's clearance to the wall or to a real obstacle reaches 0, at a step end or
  between two (``model.certified_clearance``: the exact clearances at the step ends and a bound on their
  rate over each step, the steps halved where it does not clear them);
* a lidar scan that changes the map (scans at t = n / rate; those that change only the clusters are
  applied as they come).

Looking costs about as much for eight chunks as for one (it is Python, called once), so on a fixed map,
where the only event is a collision (which ends the run), the runner integrates several chunks, each
still ended at its own chunk end, and looks once at all of them: one chunk at the start, twice as many
after every look that finds nothing, up to MAX_BATCH. The steps are the same as chunk by chunk, and so
is a run that stops at a chunk end (the goal reached: it goes back to that end). A look ahead that finds
a collision keeps the chunks before it, locates the crossing again on its own chunk and redoes that
chunk from its start; the redo's first step is the integrator's last step size (Drake keeps it across a
rewind), which a look ahead leaves elsewhere, so from that chunk's start to the contact the steps may
differ, and the contact with them, by rounding. A map that grows looks after every chunk: a discovery
or a scan would throw the chunks looked ahead away.

A crossing between two step ends is located by Brent's method on the interpolated trajectory, to 1e-12 s.
The chunk is then integrated again from its start to the event time (so the state there is the
integrator's, not an interpolation), the map update is written into the compiled system's parameters (or
the run ends, for a collision), and the chunk goes on from there. Like a witness function, the discovery
check sees the sign of the margins at step ends (a margin crossed and recrossed within one step is a
discovery missed for a moment, found at the next approach); the collision check does not.

After the run the same certified search gives the least clearance to each shape along the whole
interpolated path, within CLEARANCE_TOL_M.

After the run the logged signals are computed at the log times from the interpolated steps
(``hermite``) and the compiled systems' output equations, vectorised: no logger ends a step.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, InitializeParams, Simulator
from scipy.optimize import brentq

from ..model.certified_clearance import ClearanceSearch, search
from ..model.dither import max_dither_norm
from ..model.footprint import clearance_rows_of
from .dense_contact import TOUCH_M, contact_stop, world_bending
from .hermite import sample, stencil_switches, step_speed_bounds
from ..wiring.map_slots import SlotOverflow
from ..wiring.compiled_loop import build_compiled_loop, runs_probe_loop
from ..wiring.loops import loop_builder
from ..wiring.names import Port, System
from ..wiring.robots import motion
from .trajectory import Piece, Trajectory, held

__all__ = ["CHUNK_S", "chunk_ends", "configured_simulator", "log_times", "run_compiled_loop"]

LOOP_SPEED_MARGIN = 1.01  # our choice: the interpolant may outrun the loop's bound by its own error (1e-6)
SWITCH_GAP_S = 1e-9  # our choice: a stencil switch is bracketed this close (a part that short moves < 1e-8 m)
CLEARANCE_TOL_M = 5e-7  # our choice: the run's least clearance is found within 5e-7 m of the interpolated
# path's (the interpolant itself is within the integrator's error of the solution, about 1e-6 m by default)
MAX_BATCH = 8  # our choice: at most 8 chunks (4 s) integrated before one look for events (measured: 60 s of
# particle_static at fixed steps T/5.25 with logging, 0.085 s -> 0.078 s a run; 150 s, about 0.01 s)
CHUNK_S = 0.5  # our choice: every run advances to every multiple of 0.5 s (progress, stop checks), whether or
# not progress is shown, so that results do not depend on it and a shorter run is the start of a longer one


def configured_simulator(scenario, diagram, context=None) -> Simulator:
    """A Simulator of ``diagram`` (in ``context``, or a new one) with the scenario's SimulatorConfig, its
    Context's accuracy the integrator's: that also sets the witness isolation window (accuracy x 1 s: with
    the default 1e-7, an event such as a proximity discovery is placed within 1e-7 s of its crossing)."""
    simulator = Simulator(diagram, context)
    ApplySimulatorConfig(scenario.simulator, simulator)
    if simulator.get_integrator().get_target_accuracy() > 0:
        simulator.get_mutable_context().SetAccuracy(simulator.get_integrator().get_target_accuracy())
    return simulator


def chunk_ends(duration: float) -> list[float]:
    """The times a run advances to, one after the other: every multiple of CHUNK_S, then the duration."""
    return [CHUNK_S * i for i in range(1, int(np.ceil(duration / CHUNK_S)))] + [duration]


@dataclasses.dataclass
class _Event:
    time: float
    kind: str  # "proximity", "collision" or "scan"
    detail: object = None  # obstacle indices, the shape's clearance row, or the index of the scan


def log_times(duration: float, period: float) -> np.ndarray:
    """The modular loggers' sample times: every ``period`` from 0 to ``duration`` included."""
    t = np.arange(int(np.floor(duration / period + 1e-9)) + 1) * period
    return t[t <= duration]  # k period rounded above the duration is not logged (the run stops before it)


class _Runner:
    """One run of a CompiledLoop: the simulator, the map state, the pieces of trajectory so far."""

    def __init__(self, scenario, loop):
        self.scenario, self.loop = scenario, loop
        self.simulator = configured_simulator(scenario, loop.diagram, loop.context)
        self.integrator = self.simulator.get_integrator()
        self.simulator.Initialize()
        self.held_logs = self._held_logs()
        self.trajectory = Trajectory(self.simulator, self._derivatives, self.periods)
        self.rules = loop.rules
        self.state = loop.initial_map_state
        self.params = loop.map_parameters(self.state) if self.state is not None else np.zeros(0)
        self.counts = np.zeros(2, dtype=np.int64)  # steps, derivative evaluations before the last re-initialisation
        self.next_scan = 0  # index of the next lidar scan to take
        self.stop = None
        self.field = scenario.make_source_field()
        self.world = scenario.make_world()
        self.footprint = scenario.make_footprint()
        self.motion = motion(scenario.robot, scenario.esc, probe_loop=runs_probe_loop(scenario),
                             dimension=scenario.dimension)
        first = loop.compiled.continuous_offset[self.motion.leaf]
        self.position_columns = list(range(first, first + self.motion.dimension))
        turn = self.footprint.turn_radius
        self.heading = (first + 2, turn) if self.motion.heading and turn > 0 else None
        # a piece's own interpolant serves its positions alone (events, the certified clearance): the
        # columns the robot's position and pose read, so a large plant's other equations are not evaluated
        self.position_ports = [Port.Q] + ([Port.POSE] if Port.POSE in loop.signal_ports else [])
        self.trajectory.piece_columns = sorted(set(loop.columns_read(self.position_ports))
                                               | set(self.position_columns)
                                               | ({self.heading[0]} if self.heading else set()))

    @property
    def context(self):
        return self.simulator.get_mutable_context()

    # -- the trajectory ----------------------------------------------------------------------------
    def _held_logs(self) -> dict:
        """{key: (VectorLogSink, period)} of the held signals: each discrete group's state (key: group
        index) and the noise samples (key: the noise source's name)."""
        compiled = self.loop.compiled
        out = {g: (compiled.state_logs[g], compiled.built[g].period) for g in compiled.state_logs}
        if self.loop.noise_log is not None:
            out[System.MEASUREMENT_NOISE] = (self.loop.noise_log, self.loop.noise_period)
        return out

    def _held(self, key, times, right=None) -> np.ndarray:
        log, period = self.held_logs[key]
        current = log.get_input_port(0).Eval(log.GetMyContextFromRoot(self.context))
        return held(log.FindLog(self.context), period, times, right, (current, self.context.get_time()))

    @property
    def periods(self) -> list:
        return [period for _, period in self.held_logs.values()]

    def _states(self, t, X, right=None):
        """states(leaf) for ``CompiledLoop.evaluate``: continuous ones from X, discrete ones as logged."""
        def states(leaf):
            g, part = self.loop.compiled.state_slice(leaf)
            return X[:, part] if g is None else self._held(g, t, right)[:, part]
        return states

    def _replaced(self, t, right=None) -> dict:
        out = {}
        if self.loop.noise_log is not None:
            out[System.MEASUREMENT_NOISE] = self._held(System.MEASUREMENT_NOISE, t, right)
        if self.loop.source_field is not None:  # continuous: no left and right limits
            out[System.SOURCE_TRAJECTORY] = np.column_stack(self.loop.source_field.source_position(np.asarray(t)))
        return out

    def _derivatives(self, t, X, params, right, columns=None) -> np.ndarray:
        return self.loop.evaluate([], t, self._states(t, X, right), params, self._replaced(t, right),
                                  derivatives=True, columns=columns)["derivatives"]

    def _positions(self, piece: Piece, t):
        """{q, pose} at the times t of the piece (at its own step ends without interpolating, once)."""
        if t is piece.breaks:
            if piece.positions is None:
                piece.positions = self.positions(t, piece.X)
            return piece.positions
        t = np.atleast_1d(t)
        return self.positions(t, self.trajectory.state_at(piece, t))

    def positions(self, t, X) -> dict:
        """{q: (m, 2), pose: (m, 3) or None} at the times t from the continuous states X (m rows)."""
        out = self.loop.evaluate(self.position_ports, t, self._states(t, X))
        return {Port.Q: out[Port.Q], Port.POSE: out.get(Port.POSE)}

    def _f0(self, t: float, q) -> float:
        if self.loop.noise_log is None:
            return float(self.field.f0(*q, t=t))
        return float(self.field.measured_f0(*q, t=t, noise=self.scenario.source.noise_std * self._noise(np.array([t]))[0]))

    def _noise(self, times) -> np.ndarray:
        """The unit noise sample held at each time (the left limit at a sample time, as a logger sees)."""
        return self._held(System.MEASUREMENT_NOISE, times)[:, 0]

    # -- events ------------------------------------------------------------------------------------
    def _first_crossing(self, piece: Piece, rows, values) -> tuple[float, int] | None:
        """The earliest time some row of ``values`` (rows x step ends) goes positive -> non-positive, located
        by Brent's method on ``rows(t)`` (rows x len(t), on the interpolated trajectory); (time, row) or None."""
        if values.size == 0:
            return None
        down = (values[:, :-1] > 0) & (values[:, 1:] <= 0)
        if not down.any():
            return None
        j = int(np.argmax(down.any(axis=0)))
        a, b = piece.breaks[j], piece.breaks[j + 1]
        best = None
        for r in np.flatnonzero(down[:, j]):
            f = lambda t, r=r: rows(float(t))[r, 0]  # noqa: E731
            # the signs at the step ends are the recorded states'; the interpolant can differ from them at a
            # grazing zero (a step end left out of it): then the step's end is the crossing
            if f(a) > 0 >= f(b):
                root = brentq(f, a, b, xtol=1e-12, rtol=4 * np.finfo(float).eps)
            else:
                root = b
            if best is None or root < best[0]:
                best = (float(root), int(r))
        return best

    def _margins(self, piece: Piece):
        """Proximity margins of the undiscovered obstacles (rows): at the step ends, and at the times t."""
        def at(t):
            q = self._positions(piece, t)[Port.Q]
            return self.rules.margins(self.state, *q.T)
        return at(piece.breaks), at

    def _clearance_rows(self, p: dict) -> np.ndarray:
        """The footprint's clearance to each real shape (rows: the wall, then the obstacles) at the
        positions ``p`` ({q, pose}): signed distances, which change no faster than the footprint moves. A
        wheeled robot's footprint is centred on its pose (a unicycle's sensor q is ahead of its axle)."""
        q, pose = p[Port.Q], p[Port.POSE]
        if pose is None:
            return clearance_rows_of(self.footprint, self.world, q)
        return clearance_rows_of(self.footprint, self.world, pose[:, :2], pose[:, 2])

    def _lipschitz(self, B, X, F, starts) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """(bounds on |c'|, jumps of c, bounds on |q''| or None) of every clearance c on each interval of the
        interpolant: the position's speed (the robot's limit, or the interpolant's own plus the motion that
        is no state) and the heading's rate times the footprint's turn radius; a point robot's acceleration
        (the interpolant's own plus the dither's alpha omega^2) for the second-order bound."""
        n = max(len(B) - 1, 0)
        if self.motion.limits is not None:  # the robot's own: the same on every step
            speed, turn = self.motion.limits
            radius = 0.0 if self.heading is None else self.heading[1]
            return np.full(n, speed + radius * turn), np.zeros(n), None
        speed, jump, accel = step_speed_bounds(B, X, F, starts, self.position_columns)
        speed = speed + self.motion.extra_speed
        if self.heading is not None:
            column, radius = self.heading
            turn, turn_jump, _ = step_speed_bounds(B, X, F, starts, [column])
            return speed + radius * turn, jump + radius * turn_jump, None
        return speed, jump, accel + self.motion.extra_acceleration

    def _certified(self, piece: Piece, tol: float | None = None) -> ClearanceSearch:
        """The certified clearance search (``model.certified_clearance``) on ``piece``'s interpolant:
        its first contact with a real shape, between step ends too."""
        def at(t):
            return self._clearance_rows(self._positions(piece, t))
        # the robot's own bound, or the loop's: no interpolant unless a step needs halving
        speed = self._lipschitz(piece.breaks, None, None, None)[0] if self.motion.limits is not None \
            else self._loop_speed(piece)
        if speed is not None:
            return search(piece.breaks, at(piece.breaks), speed, at, tol)
        B, X, F, starts = self.trajectory.piece_interpolant(piece)
        speed, jump, _ = self._lipschitz(B, X, F, starts)
        return search(B, self._clearance_rows(self.positions(B, X)), speed, at, tol, jump)

    def _loop_speed(self, piece: Piece) -> float | None:
        """A bound on the probe's speed over ``piece`` from the loop's own equations, where they give one:
        the paper's loop (in phase or compensated) without noise measures y = phi - offset with phi in
        [0, 1] (f0 >= 0; 1 outside the map's free space), so y stays in [-offset, 1 - offset] while the
        map holds, the filter's eta in the hull of eta(t_0) and y, and |p_hat'| = |C| |y - eta| <= |C| E,
        E = max(1 - offset, eta(t_0)) - min(-offset, eta(t_0)); the dither adds alpha omega. None for the
        barrier's loop (psi reaches -log delta), a loop not bounded by |C| (the Newton loop), noise, the
        sampled ESC and the robots."""
        sc = self.scenario
        builder = loop_builder(sc.esc.loop)
        if self.motion.extra_speed == 0 or sc.source.noise_std > 0 or builder.uses_barrier or not builder.speed_from_C:
            return None
        eta = float(piece.X[0, self.loop.compiled.continuous_offset[System.HIGH_PASS_FILTER]])
        offset = 0.0 if self.state is None else float(self.state.map.offset)
        span = max(1.0 - offset, eta) - min(-offset, eta)
        return LOOP_SPEED_MARGIN * (abs(sc.esc.C) * max_dither_norm(sc.dimension) * span + self.motion.extra_speed)

    def clearance_minimum(self) -> ClearanceSearch:
        """The certified least clearance to each real shape over the whole run, within CLEARANCE_TOL_M.
        The interpolant changes stencil inside a step, with a small jump: each switch is bracketed by two
        step ends of the search a hair apart, so that every other part is one polynomial (no jump, no
        kink) and the jump is a part of its own."""
        B, X, F, starts = self.trajectory.full_interpolant()
        speed, jump, accel = self._lipschitz(B, X, F, starts)

        def at(t):
            return self._clearance_rows(self.positions(t, sample(B, X, F, t, starts)))
        switches, within = stencil_switches(B, starts)
        gap = np.minimum(switches - B[within], B[within + 1] - switches)
        eps = np.minimum(SWITCH_GAP_S, gap / 4)
        extra = np.concatenate([switches - eps, switches + eps])
        nodes = np.concatenate([B, extra])
        order = np.argsort(nodes, kind="stable")
        nodes = nodes[order]
        c = np.hstack([self._clearance_rows(self.positions(B, X)), at(extra)])[:, order]
        step = np.concatenate([np.arange(len(B)), within, within])[order][:-1]  # the step of each part
        step = np.minimum(step, max(len(B) - 2, 0))
        is_switch = np.concatenate([np.zeros(len(B), bool), np.ones(len(switches), bool),
                                    np.zeros(len(switches), bool)])[order][:-1]  # the part from s - eps
        speed = speed[step]
        # the switch's own part: the clearances' jump there, and what either side moves in eps
        part_jump = np.where(is_switch, np.abs(np.diff(c, axis=1)).max(axis=0, initial=0.0) + speed * SWITCH_GAP_S,
                             0.0)
        accel = None if accel is None else accel[step]
        return search(nodes, c, speed, at, CLEARANCE_TOL_M, part_jump, world_bending(self.world, speed, accel))

    def _end_clearance(self, piece: Piece) -> float:
        """The robot's least clearance [m] at the end of ``piece`` (exact, also for a point robot)."""
        p = self._positions(piece, piece.breaks)
        last = {k: None if v is None else v[-1:] for k, v in p.items()}
        return float(self._clearance_rows(last)[:, 0].min())

    def _scan_times(self, t0: float, t1: float) -> list[tuple[int, float]]:
        rate = self.rules.detection.rate
        out, n = [], self.next_scan
        while n / rate < t1 - 1e-12:
            if n / rate >= t0 - 1e-12:
                out.append((n, n / rate))
            n += 1
        return out

    def _first_event(self, piece: Piece, t0: float, t1: float) -> _Event | None:
        candidates = []
        hit = self._certified(piece).contact
        if hit is not None:
            candidates.append(_Event(hit[0], "collision", hit[1]))
        if self.rules is not None and self.rules.is_proximity and self.rules.undiscovered(self.state):
            values, at = self._margins(piece)
            found = self._first_crossing(piece, at, values)
            if found is not None:
                candidates.append(_Event(found[0], "proximity", [self.rules.undiscovered(self.state)[found[1]]]))
        horizon = min([c.time for c in candidates], default=t1)
        if self.rules is not None and not self.rules.is_proximity:
            scan = self._scans_until(piece, t0, horizon)
            if scan is not None:
                candidates.append(scan)
        return min(candidates, key=lambda c: c.time, default=None)

    def _scans_until(self, piece: Piece, t0: float, horizon: float) -> _Event | None:
        """Take the scans in (t0, horizon) on the recorded steps, in order; the first that changes the map
        is returned as an event (not applied), those before it are applied."""
        due = [(n, t) for n, t in self._scan_times(t0, horizon) if t > t0]
        if not due:
            return None
        times = np.array([t for _, t in due])
        where = self._positions(piece, times)[Port.Q]  # one interpolation, one noise look-up for all
        noise = self._noise(times) if self.loop.noise_log is not None else np.zeros(len(times))
        for (n, t), q, w in zip(due, where, noise):
            f0 = float(self.field.measured_f0(*q, t=t, noise=self.scenario.source.noise_std * w))
            new = self.rules.scan(self.state, t, q, f0)
            if new.map is not self.state.map:
                return _Event(t, "scan", n)
            self.state, self.next_scan = new, n + 1
        return None

    def _scan_now(self, t: float) -> None:
        """The scan due at the current time (the chunk's start), if any."""
        for n, ts in self._scan_times(t, t + 1e-9):
            q = self.positions(np.array([t]), self.context.get_continuous_state_vector().CopyToVector()[None, :])
            q = q[Port.Q][0]
            before = self.params
            self.state, self.next_scan = self.rules.scan(self.state, ts, q, self._f0(t, q)), n + 1
            self._update_params()
            if not self.trajectory.pieces and self.params is not before:
                self.trajectory.hold(before)  # the log at t = 0 sees the map before this first scan

    def _update_params(self) -> None:
        params = self.loop.map_parameters(self.state)
        if not np.array_equal(params, self.params):
            self.params = params
            self.loop.set_map(self.context, self.state, params)

    def _apply(self, event: _Event) -> None:
        t = self.context.get_time()
        x = self.context.get_continuous_state_vector().CopyToVector()[None, :]
        q = self.positions(np.array([t]), x)[Port.Q][0]
        if event.kind == "collision":
            self.stop = contact_stop(t, event.detail)
            return
        if event.kind == "proximity":  # with any other obstacle already within range there (a tie)
            near = event.detail + [i for i in self.rules.within_range(self.state, q) if i not in event.detail]
            self.state = self.rules.discover(self.state, near, t, q, self._f0(t, q))
        else:
            self.state, self.next_scan = self.rules.scan(self.state, t, q, self._f0(t, q)), event.detail + 1
        self._update_params()

    def aligned(self, t: float) -> float:
        """``t``, or the periodic event time a few rounding errors from it (Drake places the k-th event of
        period P at k P): a chunk end one ulp from an event would make a sliver of a step."""
        for period in self.periods:
            k = round(t / period)
            if abs(k * period - t) <= 1e-9 * max(1.0, abs(t)):
                return k * period
        return t

    def _rewind(self, saved) -> None:
        """Back to the Context ``saved`` (a chunk's start or end): the simulator re-initialised without its
        initialization events, the work of the discarded integration kept in the counts."""
        self.counts += (self.integrator.get_num_steps_taken(), self.integrator.get_num_derivative_evaluations())
        self.context.SetTimeStateAndParametersFrom(saved)
        self.simulator.Initialize(InitializeParams(suppress_initialization_events=True))

    def work(self) -> tuple[int, int]:
        """(steps, derivative evaluations) of the whole run, discarded integrations included."""
        steps, derivs = self.counts
        return (int(steps + self.integrator.get_num_steps_taken()),
                int(derivs + self.integrator.get_num_derivative_evaluations()))

    # -- the run -----------------------------------------------------------------------------------
    def advance(self, t1: float) -> None:
        """Advance to t1 (a chunk end), handling every event on the way; stops early at a collision."""
        while self.stop is None and self.context.get_time() < t1:
            t0 = self.context.get_time()
            if self.rules is not None and not self.rules.is_proximity:
                self._scan_now(t0)
            saved = self.context.Clone()
            piece = self.trajectory.integrate(t1, self.params)
            event = self._first_event(piece, t0, t1)
            if event is None:
                self.trajectory.pieces.append(piece)
            else:
                self._redo_to(saved, event)

    def advance_chunks(self, ends: list, done) -> tuple[int, bool]:
        """Advance through the chunk ends ``ends``, looking for events once for all of them (``advance``
        for each, on a map that grows or for a single chunk). ``done(t1)`` is called at each chunk end reached,
        in order, once the trajectory up to it is final (its events handled); True ends the run there.

        Returns:
            (how many of ``ends`` were passed: all, or up to the chunk holding the first event; whether
            the run ends, by ``done`` or at a collision).
        """
        if len(ends) == 1 or self.rules is not None:
            self.advance(ends[0])
            return 1, self.stop is not None or done(ends[0])
        t0 = self.context.get_time()
        starts, pieces = [], []
        for t1 in ends:
            starts.append(self.context.Clone())
            pieces.append(self.trajectory.integrate(t1, self.params))
        event = self._first_event(_joined(pieces), t0, ends[-1])
        j = len(ends) if event is None else next(i for i, p in enumerate(pieces) if event.time <= p.end)
        for k in range(j):
            self.trajectory.pieces.append(pieces[k])
            if done(ends[k]):
                if k + 1 < len(ends):  # back to the end of this chunk: what follows was a look ahead
                    self._rewind(starts[k + 1])
                return k + 1, True
        if event is None:
            return len(ends), False
        # located again on its own chunk, whose interpolant a look after every chunk uses (the joined one
        # reaches across chunk ends): the same crossing time
        self._redo_to(starts[j], self._first_event(pieces[j], float(pieces[j].breaks[0]), ends[j]) or event)
        self.advance(ends[j])
        return j + 1, self.stop is not None or done(ends[j])

    def _redo_to(self, saved, event: _Event) -> None:
        """Integrate again from ``saved`` to the event, keep that piece and apply the event. The new
        integration (whose first step is the integrator's last step size, which Drake keeps across a
        rewind) may cross a clearance a little before the first one did: then again to that crossing,
        until the robot ends within 1e-9 m of touching. A collision is applied only where the robot
        touches something at the end (clearance <= 1e-9 m): one found on the first integration may lie
        a little later on the second; the run then goes on, and the next check finds it there."""
        for _ in range(8):
            self._rewind(saved)
            piece = self.trajectory.integrate(event.time, self.params)
            if event.kind != "collision":
                break
            earlier = self._certified(piece).contact if self._end_clearance(piece) < -TOUCH_M else None
            if earlier is None:
                break
            event.time, event.detail = earlier
        self.trajectory.pieces.append(piece)
        if event.kind != "collision" or self._end_clearance(piece) <= TOUCH_M:
            self._apply(event)

    def signals(self, times: np.ndarray, names=None) -> dict:
        """The logged signals (all of them, or ``names``) at ``times``."""
        X, P = self.trajectory.samples(times)
        return self.loop.evaluate(list(self.loop.signal_ports) if names is None else names, times,
                                  self._states(times, X), P, self._replaced(times))


def _joined(pieces) -> Piece:
    """One Piece of consecutive pieces with the same map parameters, each shared step end once."""
    breaks = np.concatenate([pieces[0].breaks] + [p.breaks[1:] for p in pieces[1:]])
    return Piece(breaks, np.vstack([pieces[0].X] + [p.X[1:] for p in pieces[1:]]), pieces[0].params)


def run_compiled_loop(scenario, duration: float, progress=None, watch_factory=None, averaged: bool = False):
    """Run ``scenario``'s compiled loop for ``duration`` seconds.

    Args:
        scenario: a validated Scenario that ``can_compile``.
        duration: simulated seconds.
        progress: called with the fraction done after every chunk.
        watch_factory: given a function returning (t, p_hat) logged so far, returns a ReachWatch (or None).
        averaged: with the averaged model beside the loop (the signals then hold p_av).
    Returns:
        (simulator, log times, signals dict with ``clearance``, ``map_state``, ``stop`` and ``watch`` (None
        where they do not apply), (steps, derivative evaluations) of the whole run).

    The loop is compiled with the map slots a run usually needs; a map that outgrows them (a lidar map
    holding two or more clusters of one obstacle at once) is run again from t = 0 with every slot it could need, the same
    equations (an empty slot is beta_i = 1): the signals then hold ``recompiled`` (why, and when), the
    work counts both runs, and ``progress`` starts again from 0. SlotOverflow only if even those slots do
    not suffice.
    """
    loop = build_compiled_loop(scenario, averaged=averaged)
    try:
        return _run_loop(scenario, loop, duration, progress, watch_factory)
    except SlotOverflow as err:
        if loop.rules is None or loop.n_slots >= loop.rules.max_entries:
            raise
        first, why = err.work, f"{err}: run again from t = 0 with {loop.rules.max_entries} slots"
    simulator, times, signals, work = _run_loop(scenario, build_compiled_loop(scenario, loop.rules.max_entries, averaged),
                                                duration, progress, watch_factory)
    signals["recompiled"] = why
    return simulator, times, signals, (work[0] + first[0], work[1] + first[1])


def _run_loop(scenario, loop, duration, progress, watch_factory):
    runner = _Runner(scenario, loop)
    try:
        return _run_chunks(scenario, runner, duration, progress, watch_factory)
    except SlotOverflow as err:  # when, and the work done so far, for the rerun's account
        overflow = SlotOverflow(f"at t = {runner.context.get_time():.3f} s, {err}")
        overflow.work = runner.work()
        raise overflow from err


def _run_chunks(scenario, runner, duration, progress, watch_factory):
    grid = log_times(duration, scenario.log_period)
    watch, now = None, [0.0]  # now: the chunk end being reported (a look ahead may have integrated further)
    if watch_factory is not None:
        logged = {"t": np.zeros(0), "p_hat": np.zeros((0, scenario.dimension))}

        def read():  # p_hat at the log times since the last call, appended
            t = grid[(grid > (logged["t"][-1] if len(logged["t"]) else -1.0)) & (grid <= now[0] + 1e-12)]
            logged["t"] = np.concatenate([logged["t"], t])
            logged["p_hat"] = np.vstack([logged["p_hat"], runner.signals(t, [Port.P_HAT])[Port.P_HAT]])
            return logged["t"], logged["p_hat"]
        watch = watch_factory(read)

    def done(t1) -> bool:
        now[0] = t1
        if progress:
            progress(t1 / duration)
        return watch is not None and watch(t1)

    ends = [runner.aligned(t) for t in chunk_ends(duration)]
    i, size = 0, 1
    while i < len(ends):
        batch = ends[i : i + size]
        n, stop = runner.advance_chunks(batch, done)
        if stop:
            break
        size = min(2 * size, MAX_BATCH) if n == len(batch) else 1
        i += n
    t_end = runner.context.get_time()
    times = grid[grid <= t_end + 1e-12]
    if runner.stop is not None and times[-1] < t_end:
        times = np.append(times, t_end)  # the state at the stop itself, the touching point
    signals = runner.signals(times)
    signals.update(clearance=runner.clearance_minimum(), map_state=runner.state, stop=runner.stop, watch=watch)
    return runner.simulator, times, signals, runner.work()
