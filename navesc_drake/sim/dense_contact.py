"""The certified collision check of a Simulator's run, on the integrator's steps.

The rule is ``model.certified_clearance``'s, the same as the compiled loop's runner uses: the exact
clearance of the footprint to every real shape at the step ends, a bound on how fast it can change over
each step, and the steps halved where that bound does not clear them. A monitor records the position
(and heading) and its derivative at every step end; between step ends the path is the cubic Hermite of
the step (the quadratic through the two ends and the end's slope after a discrete or unrestricted update
at the step's start, where the slope jumps: the monitor sees a step end before the updates made there),
and its speed is bounded by the derivative's Bernstein coefficients.

After each chunk the runner asks ``check`` for a first contact within it. A contact found between step
ends (a thin obstacle crossed within one step, which a witness function, seeing the sign at step ends,
misses) sends the simulator back to the chunk's start and on to the contact, so that the state there is
the integrator's. After the run ``minimum`` gives the least clearance to each shape, within ``tol``.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.analysis import InitializeParams
from pydrake.systems.framework import EventStatus

from ..model.certified_clearance import ClearanceSearch, acceleration_bounds, point_bending, search, speed_bounds
from ..model.footprint import clearance_rows_of

__all__ = ["DenseContact", "contact_stop", "world_bending"]

TOUCH_M = 1e-9  # the robot touches a shape when its clearance is within 1e-9 m of 0
NEWTON_S = 1e-9  # our choice: the contact's time is taken as found once a Newton step would move it less
MAX_REDOS = 6  # our choice: Newton steps on the redo's end clearance (each one integration of a chunk)
_NOTHING = EventStatus.DidNothing()


def contact_stop(time_s: float, row: int) -> dict:
    """The stop record of a run that ends where the robot touches the shape of clearance row ``row``
    (``clearance_rows_of``: the wall, then the obstacles)."""
    shape = "the wall" if row == 0 else f"obstacle {row - 1}"
    return {"time_s": float(time_s), "message": f"robot touches {shape}", "shape": shape}


def world_bending(world, speed, accel):
    """A point robot's second-order bound for ``search`` (``point_bending``) in ``world``; None without a
    bound on its acceleration (a footprint that turns, a robot bounded by its own limits)."""
    if accel is None:
        return None
    radii = [getattr(o, "curvature_radius", 0.0) for o in world.obstacles]
    return point_bending(getattr(world.workspace, "radius", None), radii, speed, accel)


def _polynomials(t, X, V, cut) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Each step's polynomial in the power basis of s = (t - t_j) / h_j: (coefficients (n, 4, d), h).
    The cubic Hermite through (x, x') at both ends; after a cut at t_j (x' unknown there) the quadratic
    through x_j, x_{j+1} and x'_{j+1}."""
    h = np.diff(t)
    x0, x1 = X[:-1], X[1:]
    d0, d1 = V[:-1] * h[:, None], V[1:] * h[:, None]  # slopes in s
    cubic = np.stack([x0, d0, 3 * (x1 - x0) - 2 * d0 - d1, 2 * (x0 - x1) + d0 + d1], axis=1)
    quadratic = np.stack([x0, 2 * (x1 - x0) - d1, d1 - (x1 - x0), np.zeros_like(x0)], axis=1)
    return np.where(cut[:-1, None, None], quadratic, cubic), h


def _evaluate(coefficients, s) -> np.ndarray:
    """(m, d): the polynomials (m, 4, d) at s (m,)."""
    out = coefficients[:, 3]
    for k in (2, 1, 0):
        out = coefficients[:, k] + s[:, None] * out
    return out


class DenseContact:
    """The certified contact check and least clearance of one run.

    Args:
        scenario: the validated Scenario (its true world and the robot's footprint).
        motion: the ``wiring.robots.Motion`` of the robot's position in the simulated system's state.
        first: where that position starts in the continuous state (``compiler.groups.continuous_offset``).
        derivative: context -> the continuous state's derivative (at least at the position and heading:
            the plant's own, or the whole system's).
    """

    def __init__(self, scenario, motion, first: int, derivative, origin=None):
        self.world = scenario.make_world()
        self.footprint = scenario.make_footprint()
        self.motion = motion
        turn = self.footprint.turn_radius
        self.heading_radius = turn if motion.heading and turn > 0 else 0.0
        # a state that holds the position less q(0): q(0) added to every recorded position
        self.origin = np.r_[np.asarray(origin, dtype=float), np.zeros(int(motion.heading))] \
            if motion.from_start else None
        self.columns = list(range(first, first + motion.dimension)) + ([first + 2] if motion.heading else [])
        self.derivative = derivative
        self.t: list = []
        self.x: list = []
        self.v: list = []
        self.cut: list = []
        self._held = None  # the discrete and abstract state at the last step end, to see updates

    def _updates(self, context):
        """What an update changes: the discrete state, and the abstract state Python can read (the map; a
        random source's generator is not bound, but its sample is discrete state)."""
        discrete = tuple(context.get_discrete_state(i).CopyToVector().tobytes()
                         for i in range(context.num_discrete_state_groups()))
        abstract = []
        for i in range(context.num_abstract_states()):
            try:
                abstract.append(id(context.get_abstract_state(i).get_value()))
            except RuntimeError:  # a C++ value with no Python binding
                abstract.append(None)
        return discrete, tuple(abstract)

    def _record(self, context):
        held = self._updates(context)
        if self.t and held != self._held:
            self.cut[-1] = True  # updated at the start of the step that ends here: the slope jumped there
        self._held = held
        x = context.get_continuous_state_vector().CopyToVector()
        if self.t and context.get_time() <= self.t[-1]:
            self.t.pop(), self.x.pop(), self.v.pop(), self.cut.pop()
        self.t.append(context.get_time())
        self.x.append(x[self.columns] if self.origin is None else x[self.columns] + self.origin)
        self.v.append(np.asarray(self.derivative(context))[self.columns])
        self.cut.append(False)
        return _NOTHING

    def start(self, simulator) -> None:
        """Record every step end from now on (the simulator's monitor)."""
        simulator.set_monitor(self._record)
        self._record(simulator.get_context())

    def _truncate(self, time_s: float) -> None:
        keep = int(np.searchsorted(np.asarray(self.t), time_s, side="right"))
        del self.t[keep:], self.x[keep:], self.v[keep:], self.cut[keep:]

    def _rows(self, P: np.ndarray) -> np.ndarray:
        n = self.motion.dimension
        return clearance_rows_of(self.footprint, self.world, P[:, :n], P[:, n] if P.shape[1] > n else None)

    def _search(self, lo: int, tol=None) -> ClearanceSearch:
        t = np.asarray(self.t[lo:])
        X, V, cut = np.asarray(self.x[lo:]), np.asarray(self.v[lo:]), np.asarray(self.cut[lo:])
        coefficients, h = _polynomials(t, X, V, cut)
        s = np.linspace(0.0, 1.0, 4)
        values = np.stack([_evaluate(coefficients, np.full(len(h), sj)) for sj in s], axis=1)
        bending = None
        if self.motion.limits is not None:  # the robot's own
            speed = np.full(len(h), self.motion.limits[0] + self.heading_radius * self.motion.limits[1])
        else:
            n = self.motion.dimension
            speed = speed_bounds(values[:, :, :n], h) + self.motion.extra_speed
            if self.heading_radius > 0:
                speed += self.heading_radius * speed_bounds(values[:, :, n:n + 1], h)
            elif self.motion.extra_speed == 0:  # a point robot: the second-order bound of ``point_bending``
                bending = world_bending(self.world, speed, acceleration_bounds(values[:, :, :n], h))

        def at(times):
            j = np.clip(np.searchsorted(t, times, side="right") - 1, 0, len(h) - 1)
            return self._rows(_evaluate(coefficients[j], (times - t[j]) / np.maximum(h[j], 1e-300)))
        return search(t, self._rows(X), speed, at, tol, 0.0, bending)

    def check(self, simulator, saved, stop_time: float | None) -> tuple[float, int] | None:
        """After a chunk from the Context ``saved`` (run to its end, or to ``stop_time`` where the run
        stopped): the first contact within it, or None. A contact before the stop sends the simulator
        back to ``saved`` and on to the contact; the contact is then returned."""
        lo = max(int(np.searchsorted(np.asarray(self.t), saved.get_time(), side="left")), 0)
        if len(self.t) - lo < 2:
            return None
        found = self._search(lo).contact
        if found is None or (stop_time is not None and found[0] >= stop_time - 1e-7):
            return None  # no contact, or the run's own stop (a witness's)
        time_s, row = found
        for _ in range(MAX_REDOS):  # Newton on the integrator's own clearance at the end of the redo
            self._truncate(saved.get_time())
            simulator.reset_context(saved.Clone())
            simulator.Initialize(InitializeParams(suppress_initialization_events=True))
            self._held = self._updates(simulator.get_context())
            simulator.AdvanceTo(time_s)  # a witness may stop it at the crossing, a little before
            time_s = simulator.get_context().get_time()
            P = np.asarray(self.x[-1])[None, :]
            c = float(self._rows(P)[row, 0])
            slope = float(np.dot(_gradient(self._rows, P, row), self.v[-1]))
            if abs(c) <= TOUCH_M or not slope < 0 or not math.isfinite(c) or abs(c / slope) < NEWTON_S:
                break  # touching, or the next step would move the time by less than NEWTON_S (a redo to a
                # time a rounding error from a periodic event's makes Drake's integrator step a sliver)
            time_s = max(time_s - c / slope, saved.get_time() + NEWTON_S)
        return time_s, row

    def minimum(self, tol: float) -> ClearanceSearch | None:
        """The certified least clearance to each shape over the whole run, within ``tol`` [m]."""
        return self._search(0, tol) if len(self.t) > 1 else None


def _gradient(rows, P, row, step: float = 1e-7) -> np.ndarray:
    """The gradient of one clearance row at P (1, d), by central differences."""
    out = np.zeros(P.shape[1])
    for k in range(P.shape[1]):
        dp = np.zeros_like(P)
        dp[0, k] = step
        out[k] = (rows(P + dp)[row, 0] - rows(P - dp)[row, 0]) / (2 * step)
    return out
