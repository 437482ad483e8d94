"""Sphinx configuration of the navesc-drake documentation.

Build: ``python -m sphinx -W --keep-going -b html docs docs/_build/html`` (after ``python -m pip install
".[docs]"``). The notebooks in ``notebooks/`` are copied into ``docs/notebooks/`` and executed by myst-nb
at every build, so their figures are those of the code being documented.
"""

from __future__ import annotations

import importlib
import inspect
import re
import shutil
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT))  # document the source tree beside this folder

project = "navesc-drake"
author = "the navesc-drake authors"
copyright = "the navesc-drake authors"
try:
    from importlib.metadata import version as _version

    release = _version("navesc-drake")
except Exception:  # not installed: the build still documents the source tree
    release = "0.1.0"
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "myst_nb",  # MyST Markdown and the notebooks (it brings myst_parser)
]

source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "**.ipynb_checkpoints", "jupyter_execute"]
templates_path = ["_templates"]

# --- MyST -------------------------------------------------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist", "attrs_inline"]
myst_heading_anchors = 3
myst_dmath_double_inline = True

# --- the notebooks: copied from notebooks/ and executed at every build --------------------------------
nb_execution_mode = "force"
nb_execution_timeout = 300  # seconds per cell; the slowest (two loops on a random world) takes about 20 s
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_execution_in_temp = True  # a notebook that writes files writes them in a temporary folder
nb_merge_streams = True


def _copy_notebooks() -> None:
    """notebooks/*.ipynb to docs/notebooks/ (generated, not in git), only those that changed, so that an
    incremental build re-executes only an edited notebook."""
    target = DOCS / "notebooks"
    target.mkdir(exist_ok=True)
    sources = sorted((ROOT / "notebooks").glob("*.ipynb"))
    for stale in set(target.glob("*.ipynb")) - {target / s.name for s in sources}:
        stale.unlink()
    for source in sources:
        copy = target / source.name
        if not copy.exists() or copy.read_bytes() != source.read_bytes():
            shutil.copy2(source, copy)


_copy_notebooks()

# --- API reference ----------------------------------------------------------------------------------
autosummary_generate = True
autosummary_ignore_module_all = False  # a module's __all__ is its public API
autodoc_default_options = {"members": True, "member-order": "bysource"}
autodoc_typehints = "description"
autodoc_typehints_description_target = "documented_params"
autodoc_class_signature = "mixed"
autodoc_preserve_defaults = True
napoleon_google_docstring = True
napoleon_numpy_docstring = False
napoleon_use_rtype = False
napoleon_custom_sections = ["Ports"]  # the LeafSystems' port lists, as a section of their own

PACKAGES = ("navesc_drake", "navesc_drake.systems", "navesc_drake.config", "navesc_drake.wiring", "navesc_drake.sim")


def _is_template(obj) -> bool:
    """A Drake scalar-type template (``HighPassFilter_``), documented through its float instantiation."""
    from pydrake.common.cpp_template import TemplateBase

    return isinstance(obj, TemplateBase)


def _name_float_instantiations() -> None:
    """Each templated LeafSystem ``X = X_[None]`` is a class whose ``__name__`` is ``X_𝓣float𝓤``; autodoc
    would show it as an alias. Name it ``X`` for this process (the documentation build) only."""
    import navesc_drake.systems as systems

    for name in systems.__all__:
        obj = getattr(systems, name)
        if inspect.isclass(obj) and obj.__name__ != name and "𝓣" in obj.__name__:
            obj.__name__ = name
            obj.__qualname__ = name


def _reexports() -> dict[str, list[str]]:
    """For each package that re-exports names, the names of the modules that define them (where each is
    documented)."""
    out = {}
    for package in PACKAGES:
        module = importlib.import_module(package)
        names = []
        for name in getattr(module, "__all__", []):
            obj = getattr(module, name)
            if _is_template(obj):
                continue
            full = f"{getattr(obj, '__module__', None) or package}.{name}"
            # relative to the package where it is inside it (autosummary's rule for the current module)
            names.append(full.removeprefix(package + "."))
        out[package] = names
    return out


_name_float_instantiations()
autosummary_context = {"reexports": _reexports()}


def _skip_members(app, what, name, obj, skip, options):
    """Skip the scalar-type templates (documented through ``X``) and, in a class, Drake's framework methods
    (``DoCalcTimeDerivatives``, ``ToAutoDiffXd``, ...): they are Drake's API, documented by Drake."""
    from pydrake.systems.framework import LeafSystem

    if _is_template(obj):
        return True
    if what == "class" and (hasattr(LeafSystem, name) or "𝓣" in name):
        return True
    return None


def _system_signature(app, what, name, obj, options, signature, return_annotation):
    """A LeafSystem built by Drake's TemplateSystem takes its arguments in ``_construct``: show those
    (without ``self`` and the scalar converter)."""
    if what != "class" or not hasattr(obj, "_construct"):
        return None
    sig = inspect.signature(obj._construct)
    params = [p.replace(annotation=inspect.Parameter.empty) for p in sig.parameters.values()
              if p.name not in ("self", "converter")]
    return str(sig.replace(parameters=params, return_annotation=inspect.Signature.empty)), return_annotation


_LITERAL = re.compile(r"(``.+?``)")


def _literal_pipes(app, what, name, obj, options, lines):
    """The docstrings are plain text with the maths written as in the code: ``|p - c|`` is a norm, not an
    reStructuredText substitution. Escape ``|`` outside inline literals, so that it reads as written."""
    for i, line in enumerate(lines):
        parts = _LITERAL.split(line)
        lines[i] = "".join(part if part.startswith("``") else part.replace("|", "\\|") for part in parts)


_BEFORE_NAPOLEON: dict[int, list[str]] = {}


def _save_prose(app, what, name, obj, options, lines):
    """Napoleon reads the first line ``X: y`` of a property's docstring as its type X; here that line is
    prose (``alpha |C| / omega: the order of ...``) and the type is the annotation. Save the lines before
    napoleon sees them; ``_restore_prose`` puts them back after it."""
    if what in ("property", "attribute", "data"):
        _BEFORE_NAPOLEON[id(lines)] = list(lines)


def _restore_prose(app, what, name, obj, options, lines):
    saved = _BEFORE_NAPOLEON.pop(id(lines), None)
    if saved is not None:
        lines[:] = saved


def setup(app):
    # around napoleon (priority 500)
    app.connect("autodoc-process-docstring", _literal_pipes, priority=400)
    app.connect("autodoc-process-docstring", _save_prose, priority=401)
    app.connect("autodoc-process-docstring", _restore_prose, priority=600)
    app.connect("autodoc-skip-member", _skip_members)
    app.connect("autodoc-process-signature", _system_signature)


# --- HTML -------------------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = "navesc-drake"
html_static_path = []
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version"],
}
html_show_sourcelink = True
