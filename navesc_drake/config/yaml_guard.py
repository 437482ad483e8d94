"""What a YAML document must be before anything reads it: at most ``MAX_BYTES`` long, no key twice in one
mapping, at most ``MAX_VALUES`` values once its aliases are expanded (a "billion laughs" document, whose
anchors refer to anchors, is refused before it can grow), at most ``MAX_DEPTH`` levels of nesting (the YAML
reader recurses once a level, and Python's stack is finite) and no type tag on the document itself. Checked
on the composed node graph, where an alias is the same node object as its anchor, so nothing is expanded to
check it."""

from __future__ import annotations

import yaml

from ..errors import ScenarioError

__all__ = ["MAX_BYTES", "MAX_DEPTH", "MAX_VALUES", "check_document"]

MAX_BYTES = 1_000_000  # our choice: a scenario or sweep spec is a few kB; 1 MB holds 10,000 obstacles
MAX_VALUES = 200_000  # our choice: values of the document with every alias expanded
MAX_DEPTH = 64  # our choice: a scenario's deepest value (a sweep's grid entry) is about 6 levels down


class _Loader(yaml.SafeLoader):
    """Composes any tag (``!Disc`` ...) without constructing anything."""


def _where(node) -> str:
    return f"line {node.start_mark.line + 1}"


def _walk(node, path: str, source: str, budget: list[int], depth: int = 0) -> None:
    if depth > MAX_DEPTH:
        raise ScenarioError(f"nested more than {MAX_DEPTH} levels deep", path, source)
    budget[0] -= 1
    if budget[0] < 0:
        raise ScenarioError(f"the document expands to more than {MAX_VALUES:,} values (YAML aliases of aliases?)",
                            "", source)
    if isinstance(node, yaml.MappingNode):
        seen: dict[str, object] = {}
        for key, value in node.value:
            name = key.value if isinstance(key, yaml.ScalarNode) else "<key>"
            sub = f"{path}.{name}" if path else str(name)
            if not isinstance(key, yaml.ScalarNode) or key.tag != "tag:yaml.org,2002:str" or not name:
                raise ScenarioError(f"keys must be field names, got {name!r} ({_where(key)})", path or "<top level>",
                                    source)
            if name in seen:
                raise ScenarioError(f"duplicate key (at {_where(seen[name])} and {_where(key)})", sub, source)
            seen[name] = key
            _walk(value, sub, source, budget, depth + 1)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _walk(item, f"{path}[{i}]", source, budget, depth + 1)


def check_document(text: str, source: str) -> None:
    """Raise a one-line ScenarioError for an oversized document, a duplicate key or an alias bomb; YAML
    syntax errors are left to the reader, which names their line."""
    if len(text) > MAX_BYTES:
        raise ScenarioError(f"the file is {len(text):,} bytes; at most {MAX_BYTES:,}", "", source)
    try:
        root = yaml.compose(text, Loader=_Loader)
    except yaml.YAMLError:
        return
    except RecursionError:  # PyYAML's composer recurses once a level of nesting
        raise ScenarioError(f"nested more than {MAX_DEPTH} levels deep (the YAML reader ran out of stack)", "",
                            source) from None
    if root is None:
        return
    if isinstance(root, yaml.MappingNode) and root.tag != "tag:yaml.org,2002:map":
        raise ScenarioError(f"a type tag ({root.tag}) is not allowed here: the document is always one mapping",
                            "<top level>", source)
    _walk(root, "", source, [MAX_VALUES])
