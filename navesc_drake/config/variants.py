"""Registering a new variant: one class and one call. ``register_variant(kind, cls)`` adds ``cls`` to the
YAML tagged union of ``kind`` everywhere that union is read (a scenario's field, a sweep's grid), so that
``!ClassName {...}`` loads it, and an unknown tag is still an error naming the variants there are.

The kinds and where their unions live:

* ``obstacle``: ``world.obstacles[]``, a spec with ``build()`` (the model shape) and ``problems()``;
* ``robot``: ``robot``, a spec whose builder and motion register in ``wiring.robots`` (``register_robot``);
* ``loop``: ``esc.loop`` and a sweep's ``grid.loop[]``; its builder registers in ``wiring.loops``
  (``register_loop``);
* ``demodulation``: ``esc.demodulation``, a spec with ``phase(omega, h)``;
* ``k_policy``: ``navigation.k_policy`` and a sweep's ``grid.k_policy[]``;
* ``detection``: ``detection``;
* ``field``: ``source.field`` and a sweep's ``grid.field[]``, a spec with ``build(n)`` (a ``model.source_fields``
  field) and ``problems()``;
* ``sensor``: ``source.sensor[]``, a spec with ``system(period, initial)`` (its LeafSystem) and ``problems()``;
* ``footprint``: every wheeled robot's ``footprint``.

A variant registered twice is registered once.
"""

from __future__ import annotations

import dataclasses
import types
import typing

from .esc import EscConfig
from .robots import Mecanum, Omni, Unicycle, _Wheeled
from .scenario import NavigationConfig, Scenario, SourceConfig, WorldConfig
from .sweep_spec import GridConfig

__all__ = ["KINDS", "register_variant", "variants"]

KINDS = {
    "obstacle": ((WorldConfig, "obstacles"),),
    "robot": ((Scenario, "robot"),),
    "loop": ((EscConfig, "loop"), (GridConfig, "loop")),
    "demodulation": ((EscConfig, "demodulation"),),
    "k_policy": ((NavigationConfig, "k_policy"), (GridConfig, "k_policy")),
    "detection": ((Scenario, "detection"),),
    "field": ((SourceConfig, "field"), (GridConfig, "field")),
    "sensor": ((SourceConfig, "sensor"),),
    "footprint": ((_Wheeled, "footprint"), (Mecanum, "footprint"), (Omni, "footprint"), (Unicycle, "footprint")),
}


def _options(tp) -> tuple:
    """The variants of a union, or of the union inside ``list[...]``."""
    if typing.get_origin(tp) is list:
        return _options(typing.get_args(tp)[0])
    return typing.get_args(tp)


def _with(tp, cls):
    """``tp`` (a union, or a list of one) with ``cls`` added as its last variant."""
    if typing.get_origin(tp) is list:
        return list[_with(typing.get_args(tp)[0], cls)]
    options = typing.get_args(tp) if typing.get_origin(tp) in (typing.Union, types.UnionType) else (tp,)
    return typing.Union[tuple(options) + (cls,)]


def variants(kind: str) -> tuple:
    """The variant types of ``kind``, in the order the YAML tags list them."""
    owner, name = _kinds(kind)[0]
    return _options(_field(owner, name).type)


def _kinds(kind: str):
    try:
        return KINDS[kind]
    except KeyError:
        raise ValueError(f"unknown variant kind {kind!r}; one of {', '.join(KINDS)}") from None


def _field(owner, name) -> dataclasses.Field:
    field = owner.__dataclass_fields__[name]
    if isinstance(field.type, str):  # a postponed annotation: resolve it once, where the class is defined
        field.type = typing.get_type_hints(owner)[name]
    return field


def register_variant(kind: str, cls: type) -> type:
    """Add the dataclass ``cls`` to the YAML union of ``kind`` (``!{cls.__name__} {...}``); returns ``cls``
    (so it serves as a class decorator). TypeError for a class that is not a dataclass, or whose name
    another variant of the kind already has."""
    if not (isinstance(cls, type) and dataclasses.is_dataclass(cls)):
        raise TypeError(f"a {kind} variant is a dataclass, got {cls!r}")
    for owner, name in _kinds(kind):
        field = _field(owner, name)
        present = _options(field.type)
        if cls in present:
            continue
        if any(o.__name__ == cls.__name__ for o in present):
            raise TypeError(f"a {kind} variant named {cls.__name__} is registered already")
        field.type = _with(field.type, cls)
        owner.__annotations__[name] = field.type
    return cls
