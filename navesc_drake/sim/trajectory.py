"""A compiled run's trajectory: the integrator's step ends, recorded by a simulator monitor, and what is
sampled from them.

The monitor keeps (t, x) after every step: no step ends for a log time, and the integrator spends no
extra derivative evaluation on a dense output. A ``Piece`` is one integration with one map (the map
parameters are constant along it). Between step ends the state is the quintic Hermite of
``hermite``, whose derivatives x' = f(t, x) at the step ends are computed afterwards, vectorised,
from the compiled systems' own equations. Where a held signal changes (a discrete update, a new noise
sample: x' jumps) a piece is cut, and a stencil never crosses the cut; at such a cut the derivative
after it reads the new sample (the right limit), the one before it the old one.

``held`` reads the samples of a signal held between sample times from a logger that logs it at its own
period (where the simulator stops anyway).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.framework import EventStatus

from .hermite import sample

__all__ = ["Piece", "Trajectory", "held", "on_grid"]

GRID_TOL = 1e-9  # a time within 1e-9 (relative to the period) of k * period is the k-th sample time
_NOTHING = EventStatus.DidNothing()  # what the monitor returns after every step (Drake copies it)
MIN_GAP_S = 1e-6  # step ends closer than this to a kept neighbour are left out of the interpolation: the
# simulator's step to a chunk end or an event can be a sliver, and nodes that close make the divided
# differences of the quintic ill-conditioned


def _spaced(breaks: np.ndarray) -> np.ndarray:
    """Indices of the step ends kept: both ends, and the others at least MIN_GAP_S from their kept
    neighbours."""
    kept = [0]
    for i in range(1, len(breaks) - 1):
        if breaks[i] - breaks[kept[-1]] >= MIN_GAP_S:
            kept.append(i)
    if len(breaks) > 1:
        if len(kept) > 1 and breaks[-1] - breaks[kept[-1]] < MIN_GAP_S:
            kept.pop()
        kept.append(len(breaks) - 1)
    return np.array(kept)


@dataclasses.dataclass
class Piece:
    """One integration: step ends, states there, the map parameters in force."""

    breaks: np.ndarray
    X: np.ndarray
    params: np.ndarray
    positions: dict | None = None  # {q, pose} at the step ends, once computed
    interpolant: tuple | None = None  # (breaks, X, F, starts) for ``sample``, once computed

    @property
    def end(self) -> float:
        return float(self.breaks[-1])


def on_grid(times, period: float) -> np.ndarray:
    """Whether each time is a multiple of ``period`` (a sample time)."""
    k = np.rint(np.asarray(times) / period)
    return np.abs(np.asarray(times) / period - k) <= GRID_TOL


def held(log, period: float, times, right=None, current=None) -> np.ndarray:
    """(m, n) values of a signal held between sample times, at ``times``, from its ``log`` taken every
    ``period`` (the k-th entry, logged at k period before that sample's update, is the value held on
    ((k - 1) period, k period]) and ``current``, (the value held now, the time now): after the last
    update, not yet logged unless now is itself a sample time. At a sample time the value before that sample's update (as a logger sees it), or where
    ``right`` (a boolean mask) is set the value after it. A rewound integration logs some sample times
    twice; the later sample stands."""
    t, data = log.sample_times(), log.data()
    index = np.rint(t / period).astype(int)
    last = {k: i for i, k in enumerate(index)}  # later entries overwrite
    keys = np.array(sorted(last))
    values = data[:, [last[k] for k in keys]].T
    if current is not None:  # (value, time now): held on (floor(now / P) P, ...] once off the grid
        value, now = current
        if not on_grid([now], period)[0]:
            keys = np.r_[keys, int(np.floor(now / period)) + 1]
            values = np.vstack([values, np.asarray(value, dtype=float)[None, :]])
    x = np.asarray(times, dtype=float) / period
    want = np.ceil(x - GRID_TOL).astype(int)
    if right is not None:
        want = np.where(np.asarray(right) & on_grid(times, period), np.rint(x).astype(int) + 1, want)
    pos = np.clip(np.searchsorted(keys, want), 0, len(keys) - 1)
    return values[pos]


class Trajectory:
    """The step ends of a simulator, in pieces.

    Args:
        simulator: the Simulator whose monitor this takes over.
        derivatives: ``derivatives(t, X, params, right)`` -> (m, n) x' at the step ends (``right``: the
            rows that start a cut piece, which read the held signals' new samples).
        periods: the periods of the held signals that cut the pieces.
    """

    def __init__(self, simulator, derivatives, periods=(), piece_columns=None):
        self.simulator = simulator
        self.derivatives = derivatives
        self.piece_columns = piece_columns  # the columns a piece's own interpolant needs (None: all)
        self.periods = list(periods)
        self.pieces: list[Piece] = []
        self._full: tuple | None = None  # (number of pieces, their interpolant), once computed
        self._t: list = []
        self._x: list = []
        simulator.set_monitor(self._record)

    def _record(self, context):
        self._t.append(context.get_time())
        self._x.append(context.get_continuous_state_vector().CopyToVector())
        return _NOTHING

    def hold(self, params) -> None:
        """A piece of one point at the current time with ``params``: the map before an update made at the
        very start (a time there reads the earlier piece, as a logger sees the state before the update)."""
        context = self.simulator.get_context()
        self.pieces.append(Piece(np.array([context.get_time()]),
                                 context.get_continuous_state_vector().CopyToVector()[None, :],
                                 np.asarray(params, dtype=float)))

    def integrate(self, t_end: float, params) -> Piece:
        """Advance the simulator to ``t_end``; the Piece from its current time to there."""
        context = self.simulator.get_context()
        t0, x0 = context.get_time(), context.get_continuous_state_vector().CopyToVector()
        self._t.clear()
        self._x.clear()
        self.simulator.AdvanceTo(t_end)
        t = np.array([t0] + [v for v in self._t if v > t0])
        X = np.vstack([x0] + [x for v, x in zip(self._t, self._x) if v > t0])
        return Piece(t, X, np.asarray(params, dtype=float))

    def _cuts(self, breaks) -> np.ndarray:
        """Indices of the interior step ends where a held signal changes."""
        cut = np.zeros(len(breaks), dtype=bool)
        for period in self.periods:
            cut |= on_grid(breaks, period)
        cut[0] = cut[-1] = False
        return np.flatnonzero(cut)

    def interpolant(self, pieces, columns=None) -> tuple:
        """(breaks, X, F, starts) of ``pieces`` for ``hermite.sample``, cut where held signals
        change, with a boundary step end repeated at the start of the next sub-piece; with ``columns``,
        F (and so the interpolant) of those columns alone (NaN elsewhere)."""
        B, X, P, right, starts = [], [], [], [], []
        n = 0
        for piece in pieces:
            bounds = [0, *self._cuts(piece.breaks), len(piece.breaks) - 1]
            for a, b in zip(bounds[:-1], bounds[1:]):
                keep = a + _spaced(piece.breaks[a : b + 1])
                starts.append(n)
                B.append(piece.breaks[keep])
                X.append(piece.X[keep])
                P.append(np.repeat(piece.params[None, :], len(keep), axis=0))
                r = np.zeros(len(keep), dtype=bool)
                r[0] = True
                right.append(r)
                n += len(keep)
        B, X, P, right = np.concatenate(B), np.vstack(X), np.vstack(P), np.concatenate(right)
        return B, X, self.derivatives(B, X, P, right, columns), np.array(starts)

    def full_interpolant(self) -> tuple:
        """``interpolant`` of all the pieces so far (computed once for as long as no piece is added)."""
        if self._full is None or self._full[0] != len(self.pieces):
            self._full = (len(self.pieces), self.interpolant(self.pieces))
        return self._full[1]

    def piece_interpolant(self, piece: Piece) -> tuple:
        """``interpolant`` of one piece, of the ``piece_columns`` (computed once)."""
        if piece.interpolant is None:
            piece.interpolant = self.interpolant([piece], self.piece_columns)
        return piece.interpolant

    def state_at(self, piece: Piece, t) -> np.ndarray:
        """The state at the times ``t`` within one piece (its ``piece_columns``; NaN in the others)."""
        self.piece_interpolant(piece)
        B, X, F, starts = piece.interpolant
        return sample(B, X, F, t, starts)

    def samples(self, times) -> tuple[np.ndarray, np.ndarray]:
        """(states, map parameters) at ``times`` (a time on a boundary: the earlier piece), from the
        pieces that span them only (a run's watch samples its last chunk, not the whole run again)."""
        times = np.asarray(times, dtype=float)
        if not len(times):
            return np.zeros((0, self.pieces[0].X.shape[1])), np.zeros((0, len(self.pieces[0].params)))
        ends = np.array([p.end for p in self.pieces])
        which = np.minimum(np.searchsorted(ends, times - 1e-12, side="left"), len(self.pieces) - 1)
        first, last = int(which.min()), int(which.max())
        whole = first == 0 and last == len(self.pieces) - 1
        B, X, F, starts = self.full_interpolant() if whole else self.interpolant(self.pieces[first : last + 1])
        params = np.vstack([p.params[None, :] for p in self.pieces])[which]
        return sample(B, X, F, times, starts), params
