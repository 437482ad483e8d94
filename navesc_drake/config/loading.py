"""Reading scenario files: the raw YAML is checked against the schema (unknown or misspelt keys, wrong
types, unknown ``!Type`` tags, the pre-tag forms of older files, with the path of the offending field)
before pydrake's ``yaml_load_typed`` reads it, and the result is validated once. Every problem is a
one-line ``ScenarioError``: ``FILE: FIELD: problem``."""

from __future__ import annotations

import dataclasses
import types
import typing
from pathlib import Path

import pydrake.common.yaml as drake_yaml
import yaml
from pydrake.common.yaml import yaml_load_typed

from ..errors import ScenarioError
from .scenario import Scenario
from .validation import validate
from .yaml_guard import MAX_BYTES, Loader, check_document

__all__ = ["SCENARIO_DIR", "bundled_scenarios", "check_node", "load_scenario", "parse_scenario",
           "read_yaml", "scenario_path"]

SCENARIO_DIR = Path(__file__).parent / "scenarios"

# The forms of files written before variants were tags: (path, old key, how to write it now).
LEGACY_FORMS = (
    ("esc", "sample_ratio", "write the sampled ESC as esc.loop: !Sampled {sample_ratio: 10.0}"),
    ("esc", "speed", "write the normalized loop's speed as esc.loop: !Normalized {speed: 0.1, speed_filter: 4.0}"),
    ("esc", "speed_filter", "write it as esc.loop: !Normalized {speed: 0.1, speed_filter: 4.0}"),
    ("navigation", "adaptive_k_max", "write it as navigation.k_policy: !Adaptive {k_max: 30}"),
    ("detection", "model", "write detection as !NoDetection {}, !Proximity {range: 0.5} or !Lidar {beams: 180, ...}"),
    ("detection", "lidar", "write the lidar's fields in detection: !Lidar {beams: 180, max_range: 1.5, ...}"),
    ("robot", "model", "write robot as !Particle {}, !Mecanum {...}, !Omni {...} or !Unicycle {...}"),
)
LEGACY_STRINGS = {
    ("esc", "loop"): "write esc.loop as !Paper {}, !Sampled {sample_ratio: 10.0}, !Normalized {speed: 0.1}, !Newton {K: 0.5} or !Attenuating {kappa: 30}",
    ("navigation", "k_policy"): "write navigation.k_policy as !Fixed {}, !Increment {} or !Adaptive {k_max: 30}",
}


def _legacy_form(raw: dict, source: str) -> None:
    """A one-line error, saying how to write the new form, for a key of the pre-tag file format."""
    for section, key, hint in LEGACY_FORMS:
        part = raw.get(section)
        if isinstance(part, dict) and key in part:
            raise ScenarioError(f"the old form; {hint}", f"{section}.{key}", source)
    for (section, key), hint in LEGACY_STRINGS.items():
        part = raw.get(section)
        if isinstance(part, dict) and isinstance(part.get(key), str):
            raise ScenarioError(f"the old form; {hint}", f"{section}.{key}", source)
    robot = raw.get("robot")
    fp = robot.get("footprint") if isinstance(robot, dict) else None
    if isinstance(fp, dict) and "shape" in fp:
        raise ScenarioError("the old form; write the footprint as !Point {}, !Circle {radius: 0.2} or "
                            "!Rectangle {length: 0.986, width: 0.662}", "robot.footprint.shape", source)
    world = raw.get("world")
    obstacles = world.get("obstacles") if isinstance(world, dict) else None
    for i, o in enumerate(obstacles if isinstance(obstacles, list) else []):
        if isinstance(o, dict) and "semi_axes" in o and "_tag" not in o:
            raise ScenarioError("the old form; write an ellipse as !Ellipse {center: [x, y], semi_axes: [a, b], "
                                "angle_deg: 0.0}", f"world.obstacles[{i}]", source)


def _space_defaults(raw: dict) -> None:
    """A world in space (a workspace centre of three numbers) whose file gives no ``source.q`` weighs the
    three axes alike, q = [1, 1, 1], as a planar file's default [1, 1] does the two."""
    world, source = raw.get("world"), raw.get("source")
    ws = world.get("workspace") if isinstance(world, dict) else None
    center = ws.get("center") if isinstance(ws, dict) else None
    if isinstance(center, list) and len(center) == 3 and (source is None or isinstance(source, dict)):
        if source is None:
            raw["source"] = source = {}
        source.setdefault("q", [1.0, 1.0, 1.0])


def _prepared(raw: dict, source: str) -> None:
    """The raw document checked for the pre-tag forms, and given the defaults of a world in space."""
    _legacy_form(raw, source)
    _space_defaults(raw)


def _fields_of(tp) -> dict[str, typing.Any]:
    if dataclasses.is_dataclass(tp):
        return typing.get_type_hints(tp)
    return {f.name: f.type for f in tp.__fields__}  # pydrake-bound structs such as SimulatorConfig


def _variant(node, tp, fail):
    """The variant of union ``tp`` that the node's ``!Tag`` names (untagged: the first)."""
    options = typing.get_args(tp)
    tags = ", ".join(f"!{o.__name__}" for o in options)
    if not isinstance(node, dict):
        fail(f"expected one of {tags}, got {_brief(node)}")
    tag = node.get("_tag")
    if tag is None:
        return options[0]
    for option in options:
        if tag.lstrip("!") == option.__name__:
            return option
    fail(f"unknown type {tag}; one of {tags}")


def _number(text: str):
    """A number written as YAML 1.1 reads it as a string (``1e-3``: no dot, no exponent sign), as pydrake's
    loader takes it; None if it is not one."""
    try:
        return float(text)
    except ValueError:
        return None


SHOWN_CHARS = 80  # our choice: an offending value is quoted up to 80 characters, so the error stays one line


def _brief(node) -> str:
    """``repr(node)``, cut to SHOWN_CHARS (a value may be a list of 100,000 numbers)."""
    text = repr(node)
    return text if len(text) <= SHOWN_CHARS else text[: SHOWN_CHARS - 3] + "..."


def _shown(node) -> str:
    """A YAML value as the file would write it (cut to SHOWN_CHARS): true, false and null by identity, so
    that 1 and 0 stay numbers."""
    for value, text in ((True, "true"), (False, "false"), (None, "null (empty)")):
        if node is value:
            return text
    return _brief(node)


def _check_scalar(node, tp, fail) -> None:
    if tp is bool and not isinstance(node, bool):
        fail(f"expected true or false, got {_shown(node)}")
    elif tp is float and isinstance(node, str) and _number(node) is None:
        fail(f"expected a number, got {_brief(node)}")
    elif tp is float and not isinstance(node, str) and (isinstance(node, bool) or not isinstance(node, (int, float))):
        fail(f"expected a number, got {_shown(node)}")
    elif tp is float and isinstance(node, int) and abs(node) > 1e308:
        fail("the number is too large")
    elif tp is int and (isinstance(node, bool) or not isinstance(node, int)):
        fail(f"expected an integer, got {_shown(node)}")
    elif tp is int and abs(node) >= 2**63:
        fail("the integer is too large")
    elif tp is str and not isinstance(node, str):
        fail(f"expected a string, got {_brief(node)}")


def check_node(node, tp, path: str, source: str) -> None:
    """Walk raw YAML data against the schema type, naming the first offending field."""

    def fail(problem):
        raise ScenarioError(problem, path or "<top level>", source)

    tagged = typing.get_origin(tp) in (typing.Union, types.UnionType)  # only a choice of types takes a !Tag
    if tagged:
        tp = _variant(node, tp, fail)
    if typing.get_origin(tp) in (list, typing.List):
        if not isinstance(node, list):
            fail(f"expected a list, got {_brief(node)}")
        (item,) = typing.get_args(tp)
        for i, v in enumerate(node):
            check_node(v, item, f"{path}[{i}]", source)
        return
    if typing.get_origin(tp) in (dict, typing.Dict):
        if not isinstance(node, dict) or "_tag" in node:
            fail(f"expected a mapping of names to values, got {_brief(node)}")
        key_type, value_type = typing.get_args(tp)
        for key, value in node.items():
            if not isinstance(key, str):
                fail(f"expected names as keys, got {_brief(key)}")
            check_node(value, value_type, f"{path}.{key}", source)
        return
    if dataclasses.is_dataclass(tp) or hasattr(tp, "__fields__"):
        if not isinstance(node, dict):
            fail(f"expected a mapping, got {_brief(node)}")
        fields = _fields_of(tp)
        if "_tag" in node and not tagged:
            fail(f"a type tag ({node['_tag']}) is not allowed here: this field has only one type")
        for key, value in node.items():
            if key == "_tag":
                continue
            sub = f"{path}.{key}" if path else str(key)
            if key not in fields:
                raise ScenarioError("unknown key; expected one of " + ", ".join(fields) if fields
                                    else "unknown key; this type has no fields", sub, source)
            check_node(value, fields[key], sub, source)
        # the fields a mapping of this type must give (its ``REQUIRED``; the dataclass keeps defaults for Python
        # and for pydrake's loader, which builds every value from its default first)
        for name in getattr(tp, "REQUIRED", ()):
            if name not in node:
                raise ScenarioError(f"missing; {tp.__name__} requires it", f"{path}.{name}" if path else name, source)
        return
    _check_scalar(node, tp, fail)


def _yaml_problem(err: Exception) -> str:
    mark = getattr(err, "problem_mark", None)
    problem = getattr(err, "problem", None) or str(err).splitlines()[0]
    if mark is not None:
        return f"YAML syntax error at line {mark.line + 1}, column {mark.column + 1}: {problem}"
    return f"YAML syntax error: {problem}"


class _DataLoader(Loader):
    """pydrake's reading of raw YAML (``yaml_load_data``: a variant's ``!Tag`` kept as a ``_tag`` entry of its
    mapping), on PyYAML's C parser where it has one."""


def _variant_mapping(loader, tag, node):
    result = loader.construct_mapping(node)
    result.update({"_tag": tag})
    return result


_DataLoader.add_multi_constructor("", _variant_mapping)


def _load_data(text: str):
    """The raw data of a YAML document as pydrake's ``yaml_load_data`` gives it (root keys that begin with an
    underscore, YAML templates, dropped)."""
    raw = yaml.load(text, Loader=_DataLoader)
    if isinstance(raw, dict):
        for key in [k for k in raw if isinstance(k, str) and k.startswith("_")]:
            del raw[key]
    return raw


def _typed(schema, raw: dict, text: str):
    """``yaml_load_typed(schema=schema, data=text)`` from the raw data already read: its own merge of the
    data into the schema's defaults, without parsing the text a second time in pure Python (a 1 MB file
    takes seconds). With a pydrake that lacks that step under this name, its public loader."""
    merge = getattr(drake_yaml, "_merge_yaml_dict_into_target", None)
    options = getattr(drake_yaml, "_LoadYamlOptions", None)
    if merge is None or options is None:
        return yaml_load_typed(schema=schema, data=text)
    result = schema()
    merge(options=options(allow_yaml_with_no_schema=False, allow_schema_with_no_yaml=True, retain_map_defaults=True),
          yaml_dict=raw, target=result, target_schema=schema)
    return result


def read_yaml(text: str, schema, source: str, legacy=None):
    """``schema`` read from YAML ``text``, after checking the document and the raw data against it.

    An empty document (nothing, or comments only) is an error, as is a document that is not a mapping.
    """
    check_document(text, source)
    try:
        raw = _load_data(text) if text.strip() else None
    except Exception as err:  # PyYAML's scanner/parser errors
        raise ScenarioError(_yaml_problem(err), "", source) from None
    if raw is None:
        raise ScenarioError("the file is empty (no fields); `navesc show particle_static` prints a whole one",
                            "", source)
    if not isinstance(raw, dict):
        raise ScenarioError(f"expected a mapping of fields, got {type(raw).__name__}", "<top level>", source)
    if legacy is not None:
        legacy(raw, source)
    check_node(raw, schema, "", source)
    try:
        return _typed(schema, raw, text)
    except Exception as err:  # the walk above should have caught it; keep the one-line promise anyway
        raise ScenarioError(str(err).splitlines()[0], "", source) from None


def parse_scenario(text: str, source: str = "<scenario>") -> Scenario:
    """A validated Scenario from YAML text.

    Args:
        text: the YAML document.
        source: the name used in error messages (a file name).
    Returns:
        The Scenario, validated once.
    Raises:
        ScenarioError: one line naming the source, the field and the problem.
    """
    return validate(read_yaml(text, Scenario, source, legacy=_prepared), source)


def bundled_scenarios() -> list[str]:
    """Names of the scenarios shipped with the package."""
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))


def scenario_path(name_or_path: typing.Union[str, Path]) -> Path:
    """The YAML file for a bundled name or a path; ScenarioError if there is none."""
    text = str(name_or_path)
    if text in bundled_scenarios():
        return SCENARIO_DIR / f"{text}.yaml"
    path = Path(text)
    try:
        if path.is_file():
            return path
    except OSError as err:  # a name too long, a folder on the way without permission
        raise ScenarioError(f"cannot read: {err.strerror or err}", "", text) from None
    if path.suffix in (".yaml", ".yml") or "/" in text or path.exists():
        raise ScenarioError("no such file" if not path.exists() else "not a file", "", text)
    raise ScenarioError("not a bundled scenario (" + ", ".join(bundled_scenarios()) + ") nor a YAML file", "", text)


def read_text(path: Path, source: str) -> str:
    """The file's text, or a one-line ScenarioError; a file over MAX_BYTES is refused before it is read."""
    try:
        size = path.stat().st_size
        if size > MAX_BYTES:
            raise ScenarioError(f"the file is {size:,} bytes; at most {MAX_BYTES:,}", "", source)
        return path.read_text()
    except (OSError, UnicodeDecodeError) as err:
        raise ScenarioError(f"cannot read: {getattr(err, 'strerror', None) or err}", "", source) from None


def load_scenario(name_or_path: typing.Union[str, Path]) -> Scenario:
    """A bundled scenario by name (``navesc list``) or a YAML file, validated.

    Args:
        name_or_path: a bundled scenario's name or the path of a YAML file.
    Returns:
        The validated Scenario.
    Raises:
        ScenarioError: one line naming the file, the field and the problem.
    """
    path = scenario_path(name_or_path)
    return parse_scenario(read_text(path, str(name_or_path)), str(name_or_path))
