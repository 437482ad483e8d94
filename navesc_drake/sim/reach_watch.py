"""Stop when done: a run with ``stop_when_reached`` ends once the ESC centre has stayed within the goal
tolerance of the source for ``reach_hold_s`` seconds (after the source has come to rest). The simulator
advances in chunks; after each, the watch reads the logged p_hat since the last chunk."""

from __future__ import annotations

import numpy as np

from ..model.shapes import norms

__all__ = ["ReachWatch"]


class ReachWatch:
    """``watch(t)`` is True once p_hat has been within ``goal_tolerance`` of the source since ``t - hold``.

    Args:
        scenario: the Scenario (goal tolerance, hold time, source field).
        read: returns (t, p_hat) of the samples logged so far.
    """

    def __init__(self, scenario, read):
        self.tolerance = scenario.goal_tolerance
        self.hold = scenario.reach_hold_s
        self.field = scenario.make_source_field()
        self.rest = self.field.arrival_time()
        self.read = read
        self.inside_since = None
        self.checked = 0
        self.stopped_at = None

    def __call__(self, t_now: float) -> bool:
        t, p_hat = self.read()
        new_t, new_p = t[self.checked :], p_hat[self.checked :]
        self.checked = len(t)
        if len(new_t):
            source = np.column_stack(np.broadcast_arrays(*self.field.source_position(np.asarray(new_t, dtype=float))))
            inside = (norms(new_p - source) <= self.tolerance) & (new_t >= self.rest)
            for ti, ok in zip(new_t, inside):  # the last entry into the goal region
                if not ok:
                    self.inside_since = None
                elif self.inside_since is None:
                    self.inside_since = float(ti)
        if self.inside_since is not None and t_now - self.inside_since >= self.hold:
            self.stopped_at = float(t_now)
            return True
        return False
