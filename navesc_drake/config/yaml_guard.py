"""What a YAML document must be before anything reads it: at most ``MAX_BYTES`` long, no key twice in one
mapping, at most ``MAX_VALUES`` values once its aliases are expanded (a "billion laughs" document, whose
anchors refer to anchors, is refused before it can grow), at most ``MAX_DEPTH`` levels of nesting (the YAML
reader recurses once a level, and Python's stack is finite), no type tag on the document itself, and no tag
that is not plain data: a Python tag (``!!python/object/apply:...``, ``!!python/name:...``) is named and
refused, never constructed, and a variant's tag (``!Paper``) takes a mapping of fields.

Checked on the parser's event stream (libyaml's when PyYAML has it): nothing is composed or constructed to
check it, and an alias costs what its anchor's node holds, so nothing is expanded either."""

from __future__ import annotations

import yaml

from ..errors import ScenarioError

__all__ = ["MAX_BYTES", "MAX_DEPTH", "MAX_VALUES", "Loader", "check_document"]

MAX_BYTES = 1_000_000  # our choice: a scenario or sweep spec is a few kB; 1 MB holds 10,000 obstacles
MAX_VALUES = 200_000  # our choice: values of the document with every alias expanded
MAX_DEPTH = 64  # our choice: a scenario's deepest value (a sweep's grid entry) is about 6 levels down

# PyYAML's parser in C (libyaml) where it is built with it: the same events, ten times faster
Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

YAML_TAG = "tag:yaml.org,2002:"
PLAIN_TAGS = {  # the standard tags of plain data, by the kind of node they may mark
    yaml.ScalarEvent: {"str", "int", "float", "bool", "null"},
    yaml.SequenceStartEvent: {"seq"},
    yaml.MappingStartEvent: {"map"},
}
_RESOLVER = yaml.resolver.Resolver()


def _where(event) -> str:
    return f"line {event.start_mark.line + 1}"


def _shown_tag(tag: str) -> str:
    return "!!" + tag[len(YAML_TAG):] if tag.startswith(YAML_TAG) else tag


def _tag_problem(event) -> str | None:
    """Why the node's tag cannot be read as data, or None (no tag, or a plain one, or a variant's on a
    mapping)."""
    tag = event.tag
    if tag in (None, "!"):
        return None
    if tag.startswith(YAML_TAG + "python/"):
        return (f"a Python tag ({_shown_tag(tag)}) is not allowed: the file is data, and nothing in it is run; "
                "write the plain value")
    if tag.startswith(YAML_TAG):
        if tag[len(YAML_TAG):] in PLAIN_TAGS[type(event)]:
            return None
        return f"the tag {_shown_tag(tag)} is not plain data here; write the plain value"
    if tag.startswith("!") and not tag.startswith("!<"):
        if isinstance(event, yaml.MappingStartEvent):
            return None
        got = "a list" if isinstance(event, yaml.SequenceStartEvent) else (
            repr(event.value[:40]) if event.value else "nothing")  # our choice: 40 characters of it
        return f"a type tag ({tag}) takes a mapping of its fields, as {tag} {{}} or {tag} {{field: value}}; got {got}"
    return f"unknown tag {tag}; a type tag is written !Name {{...}}"


def _key_name(event) -> str | None:
    """A mapping key's field name, or None if the key is not a string."""
    if not isinstance(event, yaml.ScalarEvent):
        return None
    if event.tag is None:  # as the reader will resolve it: a plain 1, true or null is not a string
        tag = _RESOLVER.resolve(yaml.ScalarNode, event.value, event.implicit)
    else:
        tag = YAML_TAG + "str" if event.tag == "!" else event.tag
    return event.value if tag == YAML_TAG + "str" and event.value else None


class _Walk:
    """The state of the walk over the events: the open mappings and lists, the budget of values left, and
    what each anchor's node holds (its values, and its levels of nesting below it)."""

    def __init__(self, source: str):
        self.source = source
        self.stack: list[dict] = []  # the open nodes: path, kind, keys seen, pending key, anchor, deepest level
        self.budget = MAX_VALUES
        self.anchors: dict[str, tuple[int, int]] = {}

    def fail(self, problem: str, path: str):
        raise ScenarioError(problem, path, self.source)

    def spend(self, values: int, depth: int, path: str) -> None:
        """Count ``values`` values reaching ``depth`` levels down."""
        if depth > MAX_DEPTH:
            self.fail(f"nested more than {MAX_DEPTH} levels deep", path)
        self.budget -= values
        if self.budget < 0:
            self.fail(f"the document expands to more than {MAX_VALUES:,} values (YAML aliases of aliases?)", "")
        if self.stack:
            self.stack[-1]["deepest"] = max(self.stack[-1]["deepest"], depth)

    def node_path(self, event) -> str | None:
        """The path of the node this event starts, or None if it is a mapping's key (checked here)."""
        if not self.stack:
            return ""
        top = self.stack[-1]
        if top["kind"] == "seq":
            top["index"] += 1
            return f"{top['path']}[{top['index']}]"
        if top["key"] is None:  # this event is a key
            name = _key_name(event)
            if name is None:
                shown = event.value if isinstance(event, yaml.ScalarEvent) else "<key>"
                self.fail(f"keys must be field names, got {shown!r} ({_where(event)})", top["path"] or "<top level>")
            sub = f"{top['path']}.{name}" if top["path"] else name
            if name in top["seen"]:
                self.fail(f"duplicate key (at {_where(top['seen'][name])} and {_where(event)})", sub)
            top["seen"][name] = event
            top["key"] = sub
            return None
        path, top["key"] = top["key"], None
        return path

    def start(self, event, path: str) -> None:
        """A scalar, or the start of a mapping or a list, at ``path``."""
        depth = len(self.stack)
        problem = _tag_problem(event)
        local = event.tag is not None and event.tag.startswith("!") and event.tag != "!"
        if depth == 0 and isinstance(event, yaml.MappingStartEvent) and local:
            self.fail(f"a type tag ({event.tag}) is not allowed here: the document is always one mapping",
                      "<top level>")
        if problem:
            self.fail(problem, path or "<top level>")
        before = self.budget
        self.spend(1, depth, path)
        if isinstance(event, yaml.ScalarEvent):
            if event.anchor is not None:
                self.anchors[event.anchor] = (1, 0)
            return
        kind = "map" if isinstance(event, yaml.MappingStartEvent) else "seq"
        self.stack.append({"kind": kind, "path": path, "seen": {}, "key": None, "index": -1, "anchor": event.anchor,
                           "budget": before, "depth": depth, "deepest": depth})

    def end(self) -> None:
        """The end of the innermost open mapping or list."""
        node = self.stack.pop()
        if node["anchor"] is not None:
            self.anchors[node["anchor"]] = (node["budget"] - self.budget, node["deepest"] - node["depth"])
        if self.stack:
            self.stack[-1]["deepest"] = max(self.stack[-1]["deepest"], node["deepest"])

    def alias(self, event, path: str) -> None:
        """An alias at ``path``: it costs what its anchor's node holds, as deep as it reaches from here."""
        if any(node["anchor"] == event.anchor for node in self.stack):
            self.fail(f"the alias *{event.anchor} is inside the value it names (a value without end)", path)
        values, height = self.anchors.get(event.anchor, (1, 0))
        self.spend(values, len(self.stack) + height, path)


def check_document(text: str, source: str) -> None:
    """Raise a one-line ScenarioError for an oversized document, a duplicate key, an alias bomb, deep
    nesting or a tag that is not plain data; YAML syntax errors are left to the reader, which names their
    line."""
    if len(text) > MAX_BYTES:
        raise ScenarioError(f"the file is {len(text):,} bytes; at most {MAX_BYTES:,}", "", source)
    walk = _Walk(source)
    try:
        for event in yaml.parse(text, Loader=Loader):
            if isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
                walk.end()
            elif isinstance(event, (yaml.ScalarEvent, yaml.MappingStartEvent, yaml.SequenceStartEvent,
                                    yaml.AliasEvent)):
                path = walk.node_path(event)
                if path is None:
                    continue
                if isinstance(event, yaml.AliasEvent):
                    walk.alias(event, path)
                else:
                    walk.start(event, path)
    except yaml.YAMLError as err:  # a syntax error: the reader names its line; libyaml's own depth limit: ours
        if "nesting depth" in str(getattr(err, "problem", "")):
            raise ScenarioError(f"nested more than {MAX_DEPTH} levels deep (the YAML reader's limit)", "",
                                source) from None
