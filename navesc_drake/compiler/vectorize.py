"""Symbolic Expressions evaluated on numpy arrays: the compiled systems' output equations applied to a
whole logged trajectory at once.

The compiled paths log the state (interpolated between the integrator's recorded steps) and compute the derived
signals (phi, e, q, ...) afterwards. ``vectorize(expressions, variables)`` walks each Expression once and
returns a function of arrays, one per variable, that evaluates every expression elementwise with numpy
from a tape of operations built once. pydrake exposes no identity of shared subexpressions, so the tape
finds them by structure: an operation on the same arguments as an earlier one is that one, and a
subexpression that recurs (a navigation function's beta_i in phi and in its gradient, a wheel limit's
common factor in every wheel's equation) is computed once per evaluation.
"""

from __future__ import annotations

import operator
from typing import Sequence

import numpy as np
from pydrake.symbolic import Expression, ExpressionKind, Formula, FormulaKind

__all__ = ["vectorize"]

_UNARY = {
    ExpressionKind.Sin: np.sin, ExpressionKind.Cos: np.cos, ExpressionKind.Tan: np.tan,
    ExpressionKind.Asin: np.arcsin, ExpressionKind.Acos: np.arccos, ExpressionKind.Atan: np.arctan,
    ExpressionKind.Sinh: np.sinh, ExpressionKind.Cosh: np.cosh, ExpressionKind.Tanh: np.tanh,
    ExpressionKind.Exp: np.exp, ExpressionKind.Log: np.log, ExpressionKind.Sqrt: np.sqrt,
    ExpressionKind.Abs: np.abs, ExpressionKind.Ceil: np.ceil, ExpressionKind.Floor: np.floor,
}
_BINARY = {
    ExpressionKind.Div: np.divide, ExpressionKind.Pow: np.power, ExpressionKind.Atan2: np.arctan2,
    ExpressionKind.Min: np.minimum, ExpressionKind.Max: np.maximum,
}
_RELATIONS = {
    FormulaKind.Gt: operator.gt, FormulaKind.Geq: operator.ge, FormulaKind.Lt: operator.lt,
    FormulaKind.Leq: operator.le, FormulaKind.Eq: operator.eq, FormulaKind.Neq: operator.ne,
}


_SUM, _PRODUCT, _WHERE, _VAR, _CONST = "sum", "product", "where", "var", "const"


class _Tape:
    """The expressions flattened once into a list of numpy operations on earlier results (a tape), so
    that evaluating them again walks no symbolic tree."""

    def __init__(self, variables):
        self.slot = {v.get_id(): i for i, v in enumerate(variables)}
        self.ops: list = []  # (function or marker, argument indices or value)
        self._index: dict = {}  # (op, arguments) -> its place on the tape

    def _emit(self, op, args) -> int:
        # a constant by its bits (0.0 and -0.0 differ, NaN is itself); the rest by their argument indices
        key = (op, np.float64(args).tobytes() if op is _CONST and not isinstance(args, bool) else
               tuple(args) if isinstance(args, list) else args)
        if key not in self._index:
            self.ops.append((op, args))
            self._index[key] = len(self.ops) - 1
        return self._index[key]

    def add(self, e) -> int:
        if not isinstance(e, Expression):  # Unapply gives the constant terms of a sum or product as floats
            return self._emit(_CONST, float(e))
        kind = e.get_kind()
        _, args = e.Unapply()
        if kind == ExpressionKind.Constant:
            return self._emit(_CONST, float(args[0]))
        if kind == ExpressionKind.Var:
            return self._emit(_VAR, self.slot[args[0].get_id()])
        if kind in (ExpressionKind.Add, ExpressionKind.Mul):
            return self._emit(_SUM if kind == ExpressionKind.Add else _PRODUCT, [self.add(a) for a in args])
        if kind in _UNARY:
            return self._emit(_UNARY[kind], [self.add(args[0])])
        if kind in _BINARY:
            return self._emit(_BINARY[kind], [self.add(args[0]), self.add(args[1])])
        if kind == ExpressionKind.IfThenElse:
            return self._emit(_WHERE, [self.add_formula(args[0]), self.add(args[1]), self.add(args[2])])
        raise NotImplementedError(f"no numpy form for a symbolic {kind}")

    def add_formula(self, f: Formula) -> int:
        kind = f.get_kind()
        if kind in (FormulaKind.True_, FormulaKind.False_):
            return self._emit(_CONST, kind == FormulaKind.True_)
        _, args = f.Unapply()
        if kind in _RELATIONS:
            return self._emit(_RELATIONS[kind], [self.add(args[0]), self.add(args[1])])
        if kind in _CONNECTIVES:
            return self._emit(_CONNECTIVES[kind], [self.add_formula(a) for a in args])
        raise NotImplementedError(f"no numpy form for a symbolic {kind}")

    def run(self, arrays) -> list:
        values: list = []
        with np.errstate(all="ignore"):
            for op, args in self.ops:
                if op is _CONST:
                    values.append(args)
                elif op is _VAR:
                    values.append(arrays[args])
                elif op is _SUM:
                    values.append(sum((values[i] for i in args[1:]), start=values[args[0]]))
                elif op is _PRODUCT:
                    out = values[args[0]]
                    for i in args[1:]:
                        out = out * values[i]
                    values.append(out)
                elif op is _WHERE:
                    values.append(np.where(values[args[0]], values[args[1]], values[args[2]]))
                else:
                    values.append(op(*[values[i] for i in args]))
        return values


_CONNECTIVES = {
    FormulaKind.And: lambda *a: np.logical_and.reduce(a),
    FormulaKind.Or: lambda *a: np.logical_or.reduce(a),
    FormulaKind.Not: np.logical_not,
}


def vectorize(expressions: Sequence, variables: Sequence):
    """A function of one array per variable (broadcastable shapes) that returns the list of
    ``expressions`` evaluated elementwise, each an array of the broadcast shape.

    Args:
        expressions: Expressions (or Variables, or floats) in ``variables``.
        variables: the symbolic Variables, in the order of the function's arguments.
    """
    tape = _Tape(variables)
    roots = [tape.add(v if isinstance(v, Expression) else Expression(v)) for v in expressions]
    n = len(variables)

    def evaluate(*arrays):
        if len(arrays) != n:
            raise ValueError(f"expected {n} arrays, got {len(arrays)}")
        arrays = [np.asarray(a, dtype=float) for a in arrays]
        shape = np.broadcast_shapes(*[a.shape for a in arrays]) if arrays else ()
        values = tape.run(arrays)
        out = []
        for r in roots:
            v = values[r]
            if not (isinstance(v, np.ndarray) and v.shape == shape and v.dtype == float):
                v = np.broadcast_to(np.asarray(v, dtype=float), shape).copy()  # a constant, or a variable passed through
            elif any(v is a for a in arrays) or any(v is o for o in out):
                v = v.copy()  # never hand back a caller's own array, nor one array twice
            out.append(v)
        return out

    return evaluate
