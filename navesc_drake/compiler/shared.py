"""Common subexpressions of a group's equations, found once and lifted out.

A SymbolicVectorSystem evaluates each of its expressions as a tree, so a subexpression that occurs m times
in them is computed m times per evaluation. Drake's quadrotor is the case in point: each of its three
angular accelerations repeats the body's angular acceleration in the world frame two or three times.
``shared_subexpressions`` finds the largest subexpressions that occur at least twice (counting every
occurrence in the trees), none inside another; ``lift`` replaces them by variables. The group then
computes them once per evaluation in a stateless system of their own (``groups``), and its equations read
them as inputs.

Expressions are told apart by their printed form (Drake prints every constant to full precision and every
variable by its name; a group's variable names are unique to it), checked by ``EqualTo`` where two meet.
"""

from __future__ import annotations

from pydrake.symbolic import Expression, ExpressionKind

__all__ = ["lift", "node_count", "shared_subexpressions"]

_LEAVES = (ExpressionKind.Constant, ExpressionKind.Var)


def _children(e: Expression) -> list:
    if e.get_kind() in _LEAVES:
        return []
    return [a for a in e.Unapply()[1] if isinstance(a, Expression)]


def _graph(exprs):
    """(the distinct nodes {key: expression}, their children's keys, the keys in post-order, the roots' keys,
    each node's size as a tree)."""
    nodes, children, order = {}, {}, []

    def visit(e):
        k = str(e)
        if k in nodes:
            return k
        nodes[k] = e
        children[k] = [visit(c) for c in _children(e)]
        order.append(k)
        return k

    roots = [visit(e) for e in exprs]
    size = {}
    for k in order:
        size[k] = 1 + sum(size[c] for c in children[k])
    return nodes, children, order, roots, size


def shared_subexpressions(exprs, min_size: int = 8) -> list:
    """The largest subexpressions of ``exprs`` that occur twice or more, of ``min_size`` nodes or more, none
    inside another, largest first."""
    nodes, children, order, roots, size = _graph(exprs)
    count = dict.fromkeys(order, 0)
    for k in roots:
        count[k] += 1
    for k in reversed(order):  # parents before children
        for c in children[k]:
            count[c] += count[k]
    candidates = sorted((k for k in order if count[k] >= 2 and size[k] >= min_size and nodes[k].get_kind()
                         not in _LEAVES), key=lambda k: -size[k])
    chosen, inside = [], set()
    for k in candidates:
        if k in inside:
            continue
        chosen.append(k)
        stack = list(children[k])
        while stack:
            c = stack.pop()
            if c not in inside:
                inside.add(c)
                stack += children[c]
    return [nodes[k] for k in chosen]


def node_count(exprs) -> int:
    """The number of nodes of ``exprs`` as trees (every occurrence counted): the work of evaluating them."""
    *_, roots, size = _graph(exprs)
    return sum(size[k] for k in roots)


def lift(exprs, shared, variables) -> list:
    """``exprs`` with every occurrence of ``shared[i]`` replaced by the variable ``variables[i]``."""
    table = {}
    for e, v in zip(shared, variables):
        table[str(e)] = (e, Expression(v))
    done: dict = {}

    def rebuild(e):
        k = str(e)
        if k in done:
            return done[k]
        if k in table and table[k][0].EqualTo(e):
            out = table[k][1]
        elif e.get_kind() in _LEAVES:
            out = e
        else:
            f, args = e.Unapply()
            out = f(*[rebuild(a) if isinstance(a, Expression) else a for a in args])
        done[k] = out
        return out

    return [rebuild(e) for e in exprs]
