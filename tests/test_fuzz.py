"""Hostile input, generated: the bundled scenarios and sweep specs mutated (wrong types, NaN, infinities,
huge, negative, zero, missing, duplicated, nested values) must give exit 0 with a finite summary, or exit 2
with one line and nothing written, within 30 s: never a traceback or a hang.

Derandomised in CI (the same examples every run); ``NAVESC_FUZZ_EXAMPLES=500`` (and
``NAVESC_FUZZ_RANDOM=1`` for fresh draws) explores further.
"""

import json
import math
import os
import signal

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydrake.common.yaml import yaml_dump, yaml_load_data

from navesc_drake.app.cli import main
from navesc_drake.config.loading import SCENARIO_DIR
from navesc_drake.config.sweep_spec import SWEEP_DIR, load_sweep
from navesc_drake.errors import ScenarioError

EXAMPLES = int(os.environ.get("NAVESC_FUZZ_EXAMPLES", "40"))
RANDOM = os.environ.get("NAVESC_FUZZ_RANDOM", "") == "1"
FUZZ = settings(max_examples=EXAMPLES, deadline=None, derandomize=not RANDOM, database=None,
                suppress_health_check=list(HealthCheck))
SCENARIOS = sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))
HOSTILE = [math.nan, math.inf, -math.inf, 1e308, -1e308, -1.0, 0.0, 1e-300, 7, -5, 10**30, "text", "", True, None,
           [], [1.0, 2.0, 3.0], {}, {"x": 1}, [[1.0, 2.0]]]


def _leaves(node, path=()):
    """Every (path, value) of a YAML tree, mappings' keys and lists' items included."""
    yield path, node
    if isinstance(node, dict):
        for k, v in node.items():
            if k != "_tag":
                yield from _leaves(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _leaves(v, path + (i,))


def _mutate(data, path, how, value):
    if not path:
        return value if how == "replace" else data
    parent = data
    for p in path[:-1]:
        parent = parent[p]
    key = path[-1]
    if how == "replace":
        parent[key] = value
    elif how == "delete" and isinstance(parent, dict):
        del parent[key]
    elif how == "delete":
        parent.pop(key)
    elif how == "nest":
        parent[key] = [parent[key]]
    elif how == "duplicate" and isinstance(parent, list):
        parent.append(parent[key])
    return data


NUMERIC = [math.nan, math.inf, -math.inf, 1e308, -1e308, -1.0, 0.0, 1e-300, "x10", "x1e6", "/1e6", "neg"]
mutations = st.tuples(st.sampled_from(["number"] * 6 + ["replace"] * 3 + ["delete", "nest", "duplicate"]),
                      st.sampled_from(HOSTILE), st.integers(min_value=0, max_value=10**6))


def _numeric(old, pick):
    """A hostile number of the same type as ``old``: so the check reaches the value, past the type."""
    v = NUMERIC[pick % len(NUMERIC)]
    if isinstance(v, str):
        v = {"x10": 10 * old, "x1e6": 1e6 * old, "/1e6": old / 1e6, "neg": -old}[v]
    return int(v) if isinstance(old, int) and math.isfinite(v) and abs(v) < 2**62 else float(v)


def _apply(data, pick, how, value):
    """One mutation: ``number`` turns a numeric leaf hostile (the first numeric leaf from ``pick`` on)."""
    leaves = list(_leaves(data))
    if how == "number":
        numbers = [(p, v) for p, v in leaves if isinstance(v, (int, float)) and not isinstance(v, bool)]
        path, old = numbers[pick % len(numbers)]
        return _mutate(data, path, "replace", _numeric(old, pick // 7))
    return _mutate(data, leaves[pick % len(leaves)][0], how, value)


OUTCOMES: list = []  # (scenario, mutation, exit code, last stderr line) of every example, for inspection


class _Timeout(Exception):
    pass


def _alarm(signum, frame):
    raise _Timeout()


def _within(seconds, call):
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(seconds)
    try:
        return call()
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


@pytest.mark.slow
@FUZZ
@given(name=st.sampled_from(SCENARIOS), mutation=mutations, extra=st.booleans())
def test_mutated_scenarios_run_or_give_one_line(tmp_path_factory, capsys, name, mutation, extra):
    how, value, pick = mutation
    data = _apply(yaml_load_data(data=(SCENARIO_DIR / f"{name}.yaml").read_text()), pick, how, value)
    if extra and isinstance(data, dict):  # a second number made hostile, elsewhere
        data = _apply(data, 7 * pick + 3, "number", None)
    d = tmp_path_factory.mktemp("fuzz")
    path = d / "mutant.yaml"
    path.write_text(yaml_dump(data) if isinstance(data, dict) else json.dumps(data))
    out = d / "out"
    try:
        code = _within(30, lambda: main(["run", str(path), "--duration", "0.5", "--out", str(out), "--quiet"]))
    except _Timeout:
        pytest.fail(f"hang (30 s) on {path.read_text()[:500]}")
    err = capsys.readouterr().err
    OUTCOMES.append((name, how, code, err.strip().splitlines()[-1][:120] if err.strip() else ""))
    if os.environ.get("NAVESC_FUZZ_LOG"):
        with open(os.environ["NAVESC_FUZZ_LOG"], "a") as log:
            log.write(f"{name}\t{how}\t{value!r}\t{code}\t{OUTCOMES[-1][3]}\n")
    assert "Traceback" not in err
    if code == 2:
        errors = [line for line in err.splitlines() if line.startswith("navesc: error:")]
        assert len(errors) == 1 and not out.exists(), err
    else:
        assert code == 0, err
        summary = json.loads((out / "summary.json").read_text())
        assert math.isfinite(summary["final_error_m"]) and math.isfinite(summary["min_clearance_m"])


@FUZZ
@given(mutation=mutations)
def test_mutated_sweep_specs_load_or_give_one_line(tmp_path_factory, mutation):
    how, value, pick = mutation
    data = _apply(yaml_load_data(data=(SWEEP_DIR / "random_worlds.yaml").read_text()), pick, how, value)
    path = tmp_path_factory.mktemp("fuzz_sweep") / "spec.yaml"
    path.write_text(yaml_dump(data) if isinstance(data, dict) else json.dumps(data))
    try:
        sweep = _within(30, lambda: load_sweep(path))
    except ScenarioError as err:
        assert "\n" not in str(err)
        return
    except _Timeout:
        pytest.fail(f"hang (30 s) loading {path.read_text()[:500]}")
    assert 1 <= len(sweep.runs()) <= 100_000
