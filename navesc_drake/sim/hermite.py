"""Interpolating a solution of x' = f(t, x) from its values and derivatives at the integrator's steps.

A cubic Hermite per step (what an integrator's dense output usually is) has an error O(h^4), larger than
that of a fifth-order step when the dither turns by most of a radian per step. ``sample`` uses instead,
at each time, the quintic Hermite through (x, x') at three consecutive step ends (the step holding the
time and its nearer neighbour): error O(h^6), below the integration error of the steps themselves.

The trajectory may come in pieces (the derivative jumps between them: a map update, a discrete update, a
new noise sample); a stencil never crosses a piece boundary, and a piece of two step ends gets the cubic.
Nor does a stencil join a step to one more than ``STEP_RATIO`` times longer or shorter (a step the integrator
cut short beside a full one): the step takes its other neighbour, or the cubic on itself.
Vectorised over the times and the state's components. ``step_speed_bounds`` bounds the speed of some
components over each step, for whichever stencil ``sample`` uses there.
"""

from __future__ import annotations

import numpy as np

from ..model.certified_clearance import acceleration_bounds, speed_bounds

__all__ = ["STEP_RATIO", "sample", "stencil_switches", "step_speed_bounds"]


STEP_RATIO = 8.0  # our choice: a stencil whose two steps differ in length by more than 8 times is not used (its
# quintic amplifies what the steps' data disagree by as the ratio to the fourth power: a path that wiggles inside
# a short step, beside a long one, made a jump of 0.18 m from data 1e-6 m apart)


def _pieces(breaks, starts) -> tuple[np.ndarray, np.ndarray]:
    """(the index of each piece's first break, of its last) for ``starts`` (default: one piece)."""
    starts = np.array([0] if starts is None else starts, dtype=int)
    return starts, np.r_[starts[1:] - 1, len(breaks) - 1]


def _steps(breaks, starts) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(every step's index, the first and the last break of its piece), the steps of all pieces in order."""
    starts, ends = _pieces(breaks, starts)
    counts = np.maximum(ends - starts, 0)
    steps = np.concatenate([np.arange(a, b) for a, b in zip(starts, ends)] + [np.zeros(0)]).astype(int)
    return steps, np.repeat(starts, counts), np.repeat(ends, counts)


def _usable(breaks, i, lo, hi) -> tuple[np.ndarray, np.ndarray]:
    """For steps i of pieces lo..hi: whether the stencil with the left neighbour (from i - 1) and the one with
    the right neighbour (to i + 2) exist and have steps within ``STEP_RATIO`` of step i's length."""
    h = breaks[i + 1] - breaks[i]
    has_left, has_right = i - 1 >= lo, i + 2 <= hi
    hl = breaks[i] - breaks[np.maximum(i - 1, lo)]
    hr = breaks[np.minimum(i + 2, hi)] - breaks[i + 1]

    def ok(g):
        with np.errstate(invalid="ignore"):  # 0 x inf where a neighbour is missing: False, and masked anyway
            return (g <= STEP_RATIO * h) & (h <= STEP_RATIO * g)
    return has_left & ok(hl), has_right & ok(hr)


def _first(breaks, lo, hi, t, width) -> tuple[np.ndarray, np.ndarray]:
    """For each time, (the index of the first of the consecutive breaks around it within its piece (breaks
    lo..hi), how many: ``width``, or 2 where neither three-break stencil is usable (``_usable``)). Of two
    usable stencils, the one whose outer break is nearer."""
    i = np.clip(np.searchsorted(breaks, t, side="right") - 1, lo, hi - 1)
    if width < 3:
        return np.clip(i, lo, hi - width + 1), np.full(len(i), width)
    left_ok, right_ok = _usable(breaks, i, lo, hi)
    left_gap = t - breaks[np.maximum(i - 1, lo)]
    right_gap = breaks[np.minimum(i + 2, hi)] - t
    use_left = left_ok & (~right_ok | (left_gap < right_gap))
    return np.where(use_left, i - 1, i), np.where(left_ok | right_ok, 3, 2)


def _coefficients(z, X, F) -> tuple[np.ndarray, np.ndarray]:
    """The Newton form of the Hermite interpolant through (X, F) at the nodes z (each twice): its
    coefficients (m, 2 width, d) and nodes (m, 2 width)."""
    m, width, d = X.shape
    nodes = np.repeat(z, 2, axis=1)
    column = np.repeat(X, 2, axis=1)
    coefficients = [column[:, 0]]
    for level in range(1, 2 * width):
        size = 2 * width - level
        nxt = np.empty((m, size, d))
        for j in range(size):
            if level == 1 and j % 2 == 0:
                nxt[:, j] = F[:, j // 2]  # a repeated node: the divided difference is the slope
            else:
                nxt[:, j] = (column[:, j + 1] - column[:, j]) / (nodes[:, j + level] - nodes[:, j])[:, None]
        column = nxt
        coefficients.append(column[:, 0])
    return np.stack(coefficients, axis=1), nodes


def _horner(coefficients, nodes, t) -> np.ndarray:
    """The Newton form (``_coefficients``) evaluated at t (m,)."""
    out = coefficients[:, -1].copy()
    for level in range(coefficients.shape[1] - 2, -1, -1):
        out = coefficients[:, level] + (t - nodes[:, level])[:, None] * out
    return out


def _newton(z, X, F, t) -> np.ndarray:
    """The Hermite interpolant through (X, F) at the nodes z (each twice), evaluated at t: Newton form."""
    return _horner(*_coefficients(z, X, F), t)


def sample(breaks, values, derivatives, t, starts=None) -> np.ndarray:
    """x at the times ``t`` (m,), from x and x' at the ``breaks`` (n,): ``values`` and ``derivatives``
    (n, d).

    Args:
        breaks, values, derivatives: the step ends, non-decreasing, pieces one after another (a boundary
            step end appears at the end of one piece and again at the start of the next).
        t: the times, each within the span of the breaks.
        starts: the index of each piece's first break (default: one piece).
    Returns:
        (m, d): the quintic Hermite on three breaks of a time's piece (the cubic on a piece of two, or on a
        step with no neighbour within ``STEP_RATIO`` of its length; the value itself on a piece of one). A
        time on a boundary belongs to the earlier piece.
    """
    breaks = np.asarray(breaks, dtype=float)
    values, derivatives = np.asarray(values, dtype=float), np.asarray(derivatives, dtype=float)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    starts, ends = _pieces(breaks, starts)
    piece = np.clip(np.searchsorted(breaks[ends], t, side="left"), 0, len(starts) - 1)
    lo, hi = starts[piece], ends[piece]
    width = np.minimum(hi - lo + 1, 3)
    out = np.empty((len(t), values.shape[1]))
    for w in (1, 2, 3):
        rows = np.flatnonzero(width == w)
        if not len(rows):
            continue
        if w == 1:
            out[rows] = values[lo[rows]]
            continue
        first, used = _first(breaks, lo[rows], hi[rows], t[rows], w)
        for u in (2, 3):
            sub = used == u
            if sub.any():
                idx = first[sub, None] + np.arange(u)[None, :]
                out[rows[sub]] = _newton(breaks[idx], values[idx], derivatives[idx], t[rows[sub]])
    return out


def _stencil_bounds(breaks, values, derivatives, i, h, used, first, width, switch, bounds, accelerations):
    """Raise ``bounds`` and ``accelerations`` of the steps i where ``used`` to those of the stencil of ``width``
    breaks from ``first``; its values at ``switch`` (NaN where not used)."""
    value = np.full((len(i), values.shape[1]), np.nan)
    sub = np.flatnonzero(used)
    if not len(sub):
        return value
    idx = first[sub, None] + np.arange(width)[None, :]
    coefficients, nodes = _coefficients(breaks[idx], values[idx], derivatives[idx])
    j, hs = i[sub], h[sub]
    v = np.stack([_horner(coefficients, nodes, breaks[j] + sj * hs) for sj in np.linspace(0.0, 1.0, 2 * width)],
                 axis=1)
    bounds[j] = np.maximum(bounds[j], speed_bounds(v, hs))
    accelerations[j] = np.maximum(accelerations[j], acceleration_bounds(v, hs))
    value[sub] = _horner(coefficients, nodes, switch[sub])
    return value


def step_speed_bounds(breaks, values, derivatives, starts, columns) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """sup |x_columns'(t)| over each interval [breaks[i], breaks[i + 1]] of the interpolant of ``sample``,
    the jump of x_columns inside it, and sup |x_columns''(t)|.

    Within a step ``sample`` uses one of two stencils (the step and its left or its right neighbour), each
    a polynomial of degree 5 (3 on a piece of two step ends, or where neither neighbour is within
    ``STEP_RATIO`` of the step); the speed bound holds for those it uses. It is the
    norm of the derivative's Bernstein coefficients (``certified_clearance.speed_bounds``). Where the
    stencil changes, at the middle of the outer neighbours, the two polynomials differ by the interpolation
    error: that jump is returned, so that |x(t) - x(s)| <= bound |t - s| + jump on the step. An interval
    between two pieces (a boundary step end repeated) has length 0 and bounds 0.

    Args:
        breaks, values, derivatives, starts: as for ``sample``.
        columns: the components whose speed (their vector's norm) is bounded.
    Returns:
        (bounds, jumps, accelerations), each (len(breaks) - 1,).
    """
    breaks = np.asarray(breaks, dtype=float)
    columns = np.asarray(columns, dtype=int)
    values = np.asarray(values, dtype=float)[:, columns]
    derivatives = np.asarray(derivatives, dtype=float)[:, columns]
    bounds, jumps, accelerations = np.zeros((3, max(len(breaks) - 1, 0)))
    steps, lo_all, hi_all = _steps(breaks, starts)
    h = breaks[steps + 1] - breaks[steps]
    width = np.minimum(hi_all - lo_all + 1, 3)
    for w in (2, 3):
        rows = np.flatnonzero(width == w)
        if not len(rows):
            continue
        i, lo, hi = steps[rows], lo_all[rows], hi_all[rows]
        if w == 2:
            stencils = [(np.ones(len(i), bool), lo, 2)]
        else:
            left_ok, right_ok = _usable(breaks, i, lo, hi)
            stencils = [(left_ok, i - 1, 3), (right_ok, i, 3), (~(left_ok | right_ok), i, 2)]
        switch = 0.5 * (breaks[np.maximum(i - 1, lo)] + breaks[np.minimum(i + 2, hi)])
        at_switch = [_stencil_bounds(breaks, values, derivatives, i, h[rows], used, first, u, switch,
                                     bounds, accelerations) for used, first, u in stencils]
        if w == 3:  # a jump only where the switch lies inside the step (elsewhere one stencil holds it all)
            inside = (switch > breaks[i]) & (switch < breaks[i + 1])
            both = np.flatnonzero(left_ok & right_ok & inside)
            jumps[i[both]] = np.linalg.norm(at_switch[0][both] - at_switch[1][both], axis=1)
    return bounds, jumps, accelerations


def stencil_switches(breaks, starts=None) -> tuple[np.ndarray, np.ndarray]:
    """Where ``sample`` changes stencil inside a step: (the times, the index of the step each lies in). On
    a step i with both neighbours within ``STEP_RATIO`` of its length, between the stencils that start at
    i - 1 and at i, at the middle of the outer neighbours, (breaks[i - 1] + breaks[i + 2]) / 2, where that
    lies inside the step. Between two switches the interpolant is one polynomial."""
    breaks = np.asarray(breaks, dtype=float)
    steps, lo, hi = _steps(breaks, starts)
    left_ok, right_ok = _usable(breaks, steps, lo, hi)
    steps = steps[left_ok & right_ok]
    switch = 0.5 * (breaks[steps - 1] + breaks[steps + 2])
    inside = (switch > breaks[steps]) & (switch < breaks[steps + 1])
    return switch[inside], steps[inside]
