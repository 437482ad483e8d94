"""The package's architecture, held by tests: layers that import only the layers below them, small
functions, declared public names, variants that are registered types, and no references outside the
repository."""

import ast
import re
import typing
from pathlib import Path

import pytest

import navesc_drake

PACKAGE = Path(navesc_drake.__file__).parent
LAYERS = ["model", "systems", "config", "compiler", "wiring", "sim", "analysis", "app"]  # each may import only
# those before it; the compiler, Drake-generic, imports none of them
MODULES = sorted(p for p in PACKAGE.rglob("*.py"))


def _layer(path: Path) -> str | None:
    parts = path.relative_to(PACKAGE).parts
    return parts[0] if len(parts) > 1 and parts[0] in LAYERS else None


def _imported_layers(path: Path) -> set[str]:
    """The package layers a module imports (relative imports resolved against its own package)."""
    tree = ast.parse(path.read_text())
    here = path.relative_to(PACKAGE).parts[:-1]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = list(here[: len(here) - (node.level - 1)]) if node.level > 1 else list(here)
                target = base + (node.module.split(".") if node.module else [])
            elif node.module and node.module.startswith("navesc_drake."):
                target = node.module.split(".")[1:]
            else:
                continue
            if target and target[0] in LAYERS:
                out.add(target[0])
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("navesc_drake."):
                    out.add(alias.name.split(".")[1])
    return out


@pytest.mark.parametrize("path", [p for p in MODULES if _layer(p)], ids=lambda p: str(p.relative_to(PACKAGE)))
def test_each_layer_imports_only_the_layers_below_it(path):
    mine = LAYERS.index(_layer(path))
    above = {layer for layer in _imported_layers(path) if LAYERS.index(layer) > mine}
    assert not above, f"{path.relative_to(PACKAGE)} ({LAYERS[mine]}) imports {sorted(above)}"


@pytest.mark.parametrize("path", [p for p in MODULES if _layer(p) == "compiler"], ids=lambda p: p.name)
def test_the_compiler_is_drake_generic(path):
    """The compiler knows nothing of the project: it imports no other part of the package."""
    assert not (_imported_layers(path) - {"compiler"}), f"{path.name} imports {sorted(_imported_layers(path))}"


@pytest.mark.parametrize("path", [p for p in MODULES if _layer(p) == "model"], ids=lambda p: p.name)
def test_model_holds_no_drake_systems(path):
    text = path.read_text()
    assert "pydrake.systems" not in text and "LeafSystem" not in text.replace("LeafSystems", "")


# what model/ may take from pydrake: its scalar types and their maths, nothing of Systems or of compiling
MODEL_PYDRAKE = {
    "pydrake.math": None,  # any name: the scalar-generic functions
    "pydrake.autodiffutils": {"AutoDiffXd", "InitializeAutoDiff", "ExtractGradient", "ExtractValue"},
    "pydrake.symbolic": {"Expression", "if_then_else", "Formula", "abs", "cos", "exp", "log", "max", "min", "pow",
                         "sin", "sqrt", "tan", "atan2"},
}


def _pydrake_imports(path: Path) -> list[tuple[str, str]]:
    """(module, name) of every pydrake import in a module (name "*" for a whole-module import)."""
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("pydrake"):
            out += [(node.module, alias.name) for alias in node.names]
        elif isinstance(node, ast.Import):
            out += [(alias.name, "*") for alias in node.names if alias.name.startswith("pydrake")]
    return out


@pytest.mark.parametrize("path", [p for p in MODULES if _layer(p) == "model"], ids=lambda p: p.name)
def test_model_uses_only_pydrake_scalar_types_and_maths(path):
    wrong = []
    for module, name in _pydrake_imports(path):
        allowed = MODEL_PYDRAKE.get(module, set())
        if module not in MODEL_PYDRAKE or (allowed is not None and name != "*" and name not in allowed) or (
                name == "*" and module != "pydrake.math"):
            wrong.append(f"{module}.{name}")
    assert not wrong, f"{path.relative_to(PACKAGE)} imports {wrong}: model/ is pure maths on pydrake's scalars"


def test_the_model_purity_test_sees_compiler_machinery():
    """The checker itself: the map's compiled slots (symbolic variables) would not pass in model/."""
    imports = _pydrake_imports(PACKAGE / "wiring" / "map_slots.py")
    assert ("pydrake.symbolic", "MakeVectorContinuousVariable") in imports
    assert "MakeVectorContinuousVariable" not in MODEL_PYDRAKE["pydrake.symbolic"]


def test_the_layer_test_sees_real_imports():
    """The checker itself: a wiring module does import systems and config."""
    assert {"systems", "config"} <= _imported_layers(PACKAGE / "wiring" / "loops.py")


def _is_template_factory(node) -> bool:
    """A TemplateSystem factory (``def Foo_(T): class Impl ...; return Impl``) is a class definition in a
    function; its methods are counted instead."""
    return [type(n) for n in node.body] == [ast.ClassDef, ast.Return]


def test_no_function_is_longer_than_60_lines():
    long = []
    for path in MODULES:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and not _is_template_factory(node):
                n = node.end_lineno - node.lineno + 1
                if n > 60:
                    long.append(f"{path.relative_to(PACKAGE)}:{node.lineno} {node.name} ({n} lines)")
    assert not long, long


@pytest.mark.parametrize("path", [p for p in MODULES if p.name not in ("__init__.py", "__main__.py")],
                         ids=lambda p: str(p.relative_to(PACKAGE)))
def test_every_module_declares_its_public_names(path):
    tree = ast.parse(path.read_text())
    names = [t.id for node in tree.body if isinstance(node, ast.Assign) for t in node.targets if isinstance(t, ast.Name)]
    assert "__all__" in names or path.name == "_scalar.py", f"{path.relative_to(PACKAGE)} has no __all__"
    assert ast.get_docstring(tree), f"{path.relative_to(PACKAGE)} has no module docstring"


def test_the_code_speaks_of_the_project_alone():
    pattern = re.compile(r"design\.md|shared/|\bissue \d+|issue \d+'s|\(issue", re.IGNORECASE)
    root = PACKAGE.parent
    files = (MODULES + sorted(PACKAGE.rglob("*.yaml")) + sorted((root / "tests").glob("*.py"))
             + sorted((root / "notebooks").glob("*.ipynb")) + [root / "README.md"]
             + sorted(p for p in (root / "docs").rglob("*.md") if "_build" not in p.parts)
             + [root / "docs" / "conf.py"])
    files = [p for p in files if p.exists() and p.name != "test_architecture.py"]
    hits = [f"{p.relative_to(root)}:{i + 1}" for p in files for i, line in enumerate(p.read_text().splitlines())
            if pattern.search(line)]
    assert not hits, hits


def test_every_loop_and_robot_variant_is_registered_and_unknown_ones_are_errors():
    from navesc_drake.config.esc import LoopSpec
    from navesc_drake.config.robots import RobotSpec
    from navesc_drake.wiring.loops import LOOP_BUILDERS, loop_builder
    from navesc_drake.wiring.robots import ROBOT_BUILDERS, add_plant

    assert set(typing.get_args(LoopSpec)) == set(LOOP_BUILDERS)
    assert set(typing.get_args(RobotSpec)) == set(ROBOT_BUILDERS)

    class Unregistered:
        name = "unregistered"

    with pytest.raises(TypeError, match="no builder"):
        loop_builder(Unregistered())
    with pytest.raises(TypeError, match="no builder"):
        add_plant(None, Unregistered(), None, (0.0, 0.0))
