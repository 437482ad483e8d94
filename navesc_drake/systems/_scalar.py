"""Small helpers for scalar-generic (float, AutoDiffXd, Expression) LeafSystems."""

from __future__ import annotations

import functools
import sys

import numpy as np

from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

__all__ = ["basic_vector", "set_vector", "template_system"]


def basic_vector(T, values):
    """A BasicVector_[T] holding the float ``values`` (used for default states)."""
    if T is float:
        return BasicVector_[T]([float(v) for v in values])
    return BasicVector_[T]([T(float(v)) for v in values])


def set_vector(output, values):
    """Write the scalars ``values`` into a BasicVector output, one element at a time."""
    for i, v in enumerate(values):
        output.SetAtIndex(i, v)


def _frozen(value):
    """A list or array argument as a tuple (nested: of tuples); anything else as it is."""
    if isinstance(value, np.ndarray):
        return _frozen(value.tolist())
    if isinstance(value, list):
        return tuple(_frozen(v) for v in value)
    return value


def template_system(name):
    """``TemplateSystem.define(name)`` for a factory whose class defines ``_construct`` only, without the
    ``converter`` argument.

    The ``_construct`` it gets initialises the LeafSystem_[T] with the converter, keeps the arguments and runs
    the class's; the scalar conversion's ``_construct_copy`` constructs again from the original's arguments: a
    system here holds nothing on ``self`` that its arguments do not determine (its state and parameters live in
    the Context). Lists and arrays among the arguments are kept as tuples, so that a caller who changes
    its own list afterwards changes neither the system nor its converted copies.
    """
    scope = sys.modules[sys._getframe(1).f_globals["__name__"]]

    def decorator(factory):
        def instantiate(T):
            cls = factory(T)
            construct = cls._construct

            @functools.wraps(construct)
            def _construct(self, *args, converter=None, **kwargs):
                LeafSystem_[T].__init__(self, converter)
                self._construct_args = (tuple(_frozen(a) for a in args),
                                        {k: _frozen(v) for k, v in kwargs.items()})
                args, kwargs = self._construct_args
                construct(self, *args, **kwargs)

            def _construct_copy(self, other, converter=None):
                args, kwargs = other._construct_args
                _construct(self, *args, converter=converter, **kwargs)

            cls._construct, cls._construct_copy = _construct, _construct_copy
            return cls

        return TemplateSystem.define(name, scope=scope)(instantiate)

    return decorator
