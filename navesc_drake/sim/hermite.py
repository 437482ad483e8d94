"""Interpolating a solution of x' = f(t, x) from its values and derivatives at the integrator's steps.

A cubic Hermite per step (what an integrator's dense output usually is) has an error O(h^4), larger than
that of a fifth-order step when the dither turns by most of a radian per step. ``sample`` uses instead,
at each time, the quintic Hermite through (x, x') at three consecutive step ends (the step holding the
time and its nearer neighbour): error O(h^6), below the integration error of the steps themselves.

The trajectory may come in pieces (the derivative jumps between them: a map update, a discrete update, a
new noise sample); a stencil never crosses a piece boundary, and a piece of two step ends gets the cubic.
Vectorised over the times and the state's components. ``step_speed_bounds`` bounds the speed of some
components over each step, for whichever stencil ``sample`` uses there.
"""

from __future__ import annotations

import numpy as np

from ..model.certified_clearance import acceleration_bounds, speed_bounds

__all__ = ["sample", "stencil_switches", "step_speed_bounds"]


def _first(breaks, lo, hi, t, width) -> np.ndarray:
    """For each time, the index of the first of ``width`` consecutive breaks around it within its piece
    (breaks lo..hi)."""
    i = np.clip(np.searchsorted(breaks, t, side="right") - 1, lo, hi - 1)
    if width < 3:
        return np.clip(i, lo, hi - width + 1)
    left_gap = t - breaks[np.maximum(i - 1, lo)]
    right_gap = breaks[np.minimum(i + 2, hi)] - t
    use_left = (i + 2 > hi) | ((i - 1 >= lo) & (left_gap < right_gap))
    return np.clip(np.where(use_left, i - 1, i), lo, hi - 2)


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
        (m, d): the quintic Hermite on three breaks of a time's piece (the cubic on a piece of two, the
        value itself on a piece of one). A time on a boundary belongs to the earlier piece.
    """
    breaks = np.asarray(breaks, dtype=float)
    values, derivatives = np.asarray(values, dtype=float), np.asarray(derivatives, dtype=float)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    starts = np.array([0] if starts is None else starts, dtype=int)
    ends = np.r_[starts[1:] - 1, len(breaks) - 1]  # index of each piece's last break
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
        first = _first(breaks, lo[rows], hi[rows], t[rows], w)
        idx = first[:, None] + np.arange(w)[None, :]
        out[rows] = _newton(breaks[idx], values[idx], derivatives[idx], t[rows])
    return out


def step_speed_bounds(breaks, values, derivatives, starts, columns) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """sup |x_columns'(t)| over each interval [breaks[i], breaks[i + 1]] of the interpolant of ``sample``,
    the jump of x_columns inside it, and sup |x_columns''(t)|.

    Within a step ``sample`` uses one of two stencils (the step and its left or its right neighbour), each
    a polynomial of degree 5 (3 on a piece of two step ends); the speed bound holds for both. It is the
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
    starts = np.array([0] if starts is None else starts, dtype=int)
    ends = np.r_[starts[1:] - 1, len(breaks) - 1]
    bounds, jumps = np.zeros(max(len(breaks) - 1, 0)), np.zeros(max(len(breaks) - 1, 0))
    accelerations = np.zeros(max(len(breaks) - 1, 0))
    counts = np.maximum(ends - starts, 0)
    lo_all, hi_all = np.repeat(starts, counts), np.repeat(ends, counts)
    steps = np.concatenate([np.arange(a, b) for a, b in zip(starts, ends)] + [np.zeros(0)]).astype(int)
    h = breaks[steps + 1] - breaks[steps]
    width = np.minimum(hi_all - lo_all + 1, 3)
    for w in (2, 3):
        rows = np.flatnonzero(width == w)
        if not len(rows):
            continue
        i, lo, hi = steps[rows], lo_all[rows], hi_all[rows]
        firsts = [lo] if w == 2 else [np.clip(i - 1, lo, hi - 2), np.clip(i, lo, hi - 2)]
        degree = 2 * w - 1
        s = np.linspace(0.0, 1.0, degree + 1)
        switch = 0.5 * (breaks[np.maximum(i - 1, lo)] + breaks[np.minimum(i + 2, hi)])
        at_switch = []
        for first in firsts:
            idx = first[:, None] + np.arange(w)[None, :]
            coefficients, nodes = _coefficients(breaks[idx], values[idx], derivatives[idx])
            v = np.stack([_horner(coefficients, nodes, breaks[i] + sj * h[rows]) for sj in s], axis=1)
            bounds[i] = np.maximum(bounds[i], speed_bounds(v, h[rows]))
            accelerations[i] = np.maximum(accelerations[i], acceleration_bounds(v, h[rows]))
            at_switch.append(_horner(coefficients, nodes, switch))
        if len(at_switch) == 2:
            jumps[i] = np.linalg.norm(at_switch[0] - at_switch[1], axis=1)
    return bounds, jumps, accelerations


def stencil_switches(breaks, starts=None) -> tuple[np.ndarray, np.ndarray]:
    """Where ``sample`` changes stencil inside a step: (the times, the index of the step each lies in). On
    a step i of a piece of three or more step ends, between the stencils that start at i - 1 and at i,
    at the middle of the outer neighbours, (breaks[i - 1] + breaks[i + 2]) / 2, where that lies inside the
    step. Between two switches the interpolant is one polynomial."""
    breaks = np.asarray(breaks, dtype=float)
    starts = np.array([0] if starts is None else starts, dtype=int)
    ends = np.r_[starts[1:] - 1, len(breaks) - 1]
    counts = np.maximum(ends - starts, 0)
    lo, hi = np.repeat(starts, counts), np.repeat(ends, counts)
    steps = np.concatenate([np.arange(a, b) for a, b in zip(starts, ends)] + [np.zeros(0)]).astype(int)
    inner = (steps - 1 >= lo) & (steps + 2 <= hi)
    steps = steps[inner]
    switch = 0.5 * (breaks[steps - 1] + breaks[steps + 2])
    inside = (switch > breaks[steps]) & (switch < breaks[steps + 1])
    return switch[inside], steps[inside]
