"""The agent's map as numbers: fixed slots that a compiled navigation function reads as parameters.

A map that grows during a run (``online_map``) changes the navigation function's obstacles and k. A
compiled system cannot change its expression, so the compiled map holds the initial obstacles as constants
and ``n_slots`` further obstacles as parameters, each a quadric with an active flag:

    beta_slot = s (a dx^2 + 2 b dx dy + c dy^2 - d) + (1 - s),    (dx, dy) = p - (c_x, c_y),

so an inactive slot (s = 0) contributes beta_i = 1 and an active one (s = 1) exactly the obstacle's
beta_i (every planar shape whose beta is a quadric: discs and ellipses, ``ConvexShape.quadric``). The order k
and the bumpless offset are parameters too. A map update then changes values, never the expression.

Layout of the parameter vector: [k, offset, then per slot (c_x, c_y, a, b, c, d, s)]. Where the shapes a
run may add are known in advance (proximity detection adds the true obstacles, inflated), each slot holds
its shape as constants and only its flag s is a parameter: [k, offset, s_1, ..., s_n], which a compiled
system evaluates faster (fewer variables to look up). Such a slot holds any shape whose beta is
scalar-generic (``FlagSlot``: beta_slot = s beta_i(p) + (1 - s)), a quadric one in its quadric form.

In space the shapes a run adds by lidar are spheres (its fits), each slot a ball of n + 2 numbers
(``BallSlot``):

    beta_slot = s (|p - c|^2 - r^2) + (1 - s),    layout [k, offset, then per slot (c_1, ..., c_n, r^2, s)].
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.symbolic import Expression, MakeVectorContinuousVariable

from ..model.navigation import ObstacleMap

__all__ = ["HEADER", "SLOT_SIZE", "BallSlot", "FlagSlot", "QuadricSlot", "SlotOverflow", "flag_parameters", "map_parameters",
           "parameter_count", "slot_size", "symbolic_map"]

HEADER = 2  # k, offset
SLOT_SIZE = 7  # c_x, c_y, a, b, c, d, s


class SlotOverflow(RuntimeError):
    """A map grew beyond the slots it was compiled with (the runner then compiles the loop again with
    every slot the run could need; a map beyond those goes on the modular path)."""


def slot_size(dimension: int = 2) -> int:
    """The numbers of one slot: a planar quadric's seven, a ball's n + 2 in space."""
    return SLOT_SIZE if dimension == 2 else dimension + 2


def parameter_count(n_slots: int, dimension: int = 2) -> int:
    """The length of the parameter vector of a map with ``n_slots`` slots in R^dimension."""
    return HEADER + slot_size(dimension) * n_slots


@dataclasses.dataclass(frozen=True)
class QuadricSlot:
    """One map slot, its seven numbers scalar-generic (floats or symbolic Variables)."""

    values: tuple

    @property
    def center(self):
        return self.values[0], self.values[1]

    def beta(self, x, y):
        cx, cy, a, b, c, d, s = self.values
        dx, dy = x - cx, y - cy
        return s * (a * dx * dx + 2.0 * b * dx * dy + c * dy * dy - d) + (1.0 - s)

    def grad_beta(self, x, y):
        cx, cy, a, b, c, _, s = self.values
        dx, dy = x - cx, y - cy
        return s * 2.0 * (a * dx + b * dy), s * 2.0 * (b * dx + c * dy)


@dataclasses.dataclass(frozen=True)
class BallSlot:
    """One map slot in space, a ball: values (c_1, ..., c_n, r^2, s), scalar-generic;
    beta_slot = s (|p - c|^2 - r^2) + (1 - s), grad = 2 s (p - c)."""

    values: tuple

    @property
    def center(self):
        return tuple(self.values[:-2])

    def beta(self, *p):
        *c, r2, s = self.values
        out = None
        for pi, ci in zip(p, c):
            d = pi - ci
            out = d * d if out is None else out + d * d
        return s * (out - r2) + (1.0 - s)

    def grad_beta(self, *p):
        *c, _, s = self.values
        return tuple(s * 2.0 * (pi - ci) for pi, ci in zip(p, c))


@dataclasses.dataclass(frozen=True)
class FlagSlot:
    """One map slot holding a fixed shape whose beta is not a quadric, and its flag s (a Variable):
    beta_slot = s beta(p) + (1 - s), so s = 0 contributes 1 and s = 1 the shape's own beta."""

    shape: object
    flag: object

    @property
    def center(self):
        return self.shape.center

    def beta(self, *p):
        return self.flag * self.shape.beta(*p) + (1.0 - self.flag)

    def grad_beta(self, *p):
        return tuple(self.flag * g for g in self.shape.grad_beta(*p))


def _slot_numbers(shape) -> list[float]:
    if len(shape.center) != 2:  # in space: a ball slot
        if not hasattr(shape, "radius"):
            raise ValueError(f"{type(shape).__name__} is no ball: it cannot sit in a compiled map slot in space")
        return [float(v) for v in shape.center] + [float(shape.radius) ** 2, 1.0]
    form = shape.quadric() if hasattr(shape, "quadric") else None
    if form is None:
        raise ValueError(f"{type(shape).__name__} has no quadric form: it cannot sit in a compiled map slot")
    (cx, cy), (a, b, c), d = form
    return [float(cx), float(cy), float(a), float(b), float(c), float(d), 1.0]


def map_parameters(obstacle_map: ObstacleMap, n_fixed: int, n_slots: int) -> np.ndarray:
    """The parameter vector of ``obstacle_map``: its obstacles beyond the first ``n_fixed`` in the slots
    (in order), the remaining slots inactive. SlotOverflow if they do not fit."""
    extra = obstacle_map.obstacles[n_fixed:]
    if len(extra) > n_slots:
        raise SlotOverflow(f"the map holds {len(extra)} obstacles beyond the initial ones, more than its {n_slots} slots")
    values = [float(obstacle_map.k), float(obstacle_map.offset)]
    for shape in extra:
        values += _slot_numbers(shape)
    n = obstacle_map.dimension
    inactive = [0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0] if n == 2 else [0.0] * n + [1.0, 0.0]
    values += inactive * (n_slots - len(extra))  # inactive: beta_i = 1
    return np.array(values)


def flag_parameters(obstacle_map: ObstacleMap, active) -> np.ndarray:
    """The parameter vector of a map whose slots hold fixed shapes: [k, offset, s_1, ..., s_n] with
    ``active`` the n flags."""
    return np.array([float(obstacle_map.k), float(obstacle_map.offset)] + [1.0 if a else 0.0 for a in active])


def symbolic_map(initial_map: ObstacleMap, n_slots: int, shapes=None):
    """(the ObstacleMap whose k, offset and ``n_slots`` slots are symbolic after the initial obstacles,
    the vector of its Variables). With ``shapes`` (n_slots shapes) each slot holds its shape as constants
    and only its flag is a Variable (layout of ``flag_parameters``); else every slot number is one
    (layout of ``map_parameters``: quadrics in the plane, balls in space)."""
    if shapes is None:
        n = initial_map.dimension
        size = slot_size(n)
        p = MakeVectorContinuousVariable(parameter_count(n_slots, n), "map")
        values = [tuple(Expression(v) for v in p[HEADER + size * j: HEADER + size * (j + 1)]) for j in range(n_slots)]
        slots = tuple((QuadricSlot if n == 2 else BallSlot)(v) for v in values)
    else:
        p = MakeVectorContinuousVariable(HEADER + n_slots, "map")
        slots = tuple(_flag_slot(shape, Expression(p[HEADER + j])) for j, shape in enumerate(shapes))
    m = dataclasses.replace(initial_map, obstacles=tuple(initial_map.obstacles) + slots,
                            k=Expression(p[0]), offset=Expression(p[1]))
    return m, p


def _flag_slot(shape, flag):
    """A slot holding ``shape`` as constants: in its quadric form where it has one, else its own beta."""
    form = shape.quadric() if hasattr(shape, "quadric") else None
    if form is None:
        return FlagSlot(shape, flag)
    return QuadricSlot(tuple(Expression(v) for v in _slot_numbers(shape)[:-1]) + (flag,))
