"""The checks the specs share, as data: a spec's ``RULES`` is a tuple of (field names, rule) pairs, checked in
order, and its ``problems()`` the (field, problem) pairs they give (``config.validation`` names each under
the spec's own field). A rule takes a field's name and value and returns its problems (none: the value is
fine)."""

import math

__all__ = ["FINITE", "POSITIVE", "POSITIVE_NUMBER", "POSITIVE_REAL", "Rules", "SEED", "at_most", "each", "number",
           "problems_of", "real", "rule"]


def rule(ok, problem: str):
    """The rule of one test: ``problem`` (formatted with the value as ``v``) where ``ok(value)`` is false."""
    return lambda name, v: [] if ok(v) else [(name, problem.format(v=v))]


def each(check):
    """The rule of a list: each entry by ``check``, named ``name[i]``."""
    return lambda name, values: [p for i, v in enumerate(values) for p in check(f"{name}[{i}]", v)]


def number(v) -> bool:
    """A finite int or float (true and false count as 1 and 0)."""
    return isinstance(v, (int, float)) and math.isfinite(v)


def real(v) -> bool:
    """A finite int or float, not true or false."""
    return number(v) and not isinstance(v, bool)


FINITE = rule(math.isfinite, "must be finite")
POSITIVE = rule(lambda v: math.isfinite(v) and v > 0, "must be positive, got {v:g}")
POSITIVE_NUMBER = rule(lambda v: number(v) and v > 0, "must be a positive finite number, got {v!r}")
POSITIVE_REAL = rule(lambda v: real(v) and v > 0, "must be a positive finite number, got {v!r}")
SEED = rule(lambda v: 0 <= v < 2**32, "must be from 0 to 2^32 - 1, got {v}")  # numpy's seeds


def at_most(spec, bounds: dict, out: list) -> list[tuple[str, str]]:
    """(field, problem) for each field of ``spec`` above its bound in ``bounds`` ({field: highest}), unless
    ``out`` names the field already."""
    named = {f for f, _ in out}
    return [(name, f"must be at most {high:g}, got {getattr(spec, name):g}") for name, high in bounds.items()
            if name not in named and getattr(spec, name) > high]


def problems_of(spec, rules) -> list[tuple[str, str]]:
    """(field, problem) for every field of ``spec`` that fails its rule in ``rules``, in their order."""
    return [p for names, check in rules for name in names for p in check(name, getattr(spec, name))]


class Rules:
    """What the specs that declare their checks share (a base, not a variant): ``problems()`` of ``RULES``."""

    RULES = ()

    def problems(self) -> list[tuple[str, str]]:
        """(field, problem) for what cannot make this spec."""
        return problems_of(self, self.RULES)
