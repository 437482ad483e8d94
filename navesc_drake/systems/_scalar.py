"""Small helpers for scalar-generic (float, AutoDiffXd, Expression) LeafSystems."""

from __future__ import annotations

from pydrake.systems.framework import BasicVector_

__all__ = ["basic_vector", "set_vector"]


def basic_vector(T, values):
    """A BasicVector_[T] holding the float ``values`` (used for default states)."""
    if T is float:
        return BasicVector_[T]([float(v) for v in values])
    return BasicVector_[T]([T(float(v)) for v in values])


def set_vector(output, values):
    """Write the scalars ``values`` into a BasicVector output, one element at a time."""
    for i, v in enumerate(values):
        output.SetAtIndex(i, v)

