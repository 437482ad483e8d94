"""Scalar-generic maths for the model: numpy's function for numpy arrays, pydrake.math's for the other
scalars (float, AutoDiffXd, Expression), and sums taken in the order of their terms; ``FLOATS``, the
maths of one point in plain floats (a per-step call), for code written once for numpy and for it."""

from __future__ import annotations

import functools
import math
import operator
import types

import numpy as np
import pydrake.math as dmath

__all__ = ["FLOATS", "clamp", "cos", "either", "exp", "floor", "log", "sin", "sqrt", "total"]


def either(name: str):
    """The function ``name`` of numpy for arrays, of pydrake.math for the other scalars."""
    of_arrays, of_scalars = getattr(np, name), getattr(dmath, name)
    return lambda v: of_arrays(v) if isinstance(v, np.ndarray) else of_scalars(v)


exp, log, cos, sin, sqrt, floor = (either(name) for name in ("exp", "log", "cos", "sin", "sqrt", "floor"))


def clamp(v, lo, hi):
    """v clipped to [lo, hi]: min(max(v, lo), hi)."""
    return np.clip(v, lo, hi) if isinstance(v, np.ndarray) else dmath.min(dmath.max(v, lo), hi)


def total(terms):
    """t_1 + t_2 + ... of one term or more, added in their order (no 0 to start from: an Expression, an
    AutoDiffXd or an array sum is the same object as the written-out one)."""
    return functools.reduce(operator.add, terms)


def _logaddexp(a: float, b: float) -> float:
    """log(e^a + e^b) of two floats (either may be -inf)."""
    if a == -math.inf:
        return b
    if b == -math.inf:
        return a
    return max(a, b) + math.log1p(math.exp(-abs(a - b)))


FLOATS = types.SimpleNamespace(cos=math.cos, sin=math.sin, hypot=math.hypot, maximum=max, minimum=min, exp=math.exp,
                               log=math.log, logaddexp=_logaddexp)
