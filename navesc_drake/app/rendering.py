"""Diagram graphs: ``Diagram.GetGraphvizString()`` rendered with pygraphviz (its wheel bundles Graphviz)."""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from pathlib import Path

__all__ = ["FORMATS", "diagram_svg", "render_diagram"]

FORMATS = (".svg", ".png")


@contextlib.contextmanager
def _without_fontconfig_warnings():
    """Graphviz, bundled in pygraphviz's wheel, carries its own Fontconfig, older than this machine's font
    configuration; reading it, it prints "Fontconfig warning: ... unknown element" to the process's stderr
    although the rendering is right (its text falls back to the default font). Those lines are dropped;
    any other line the C library writes is passed on."""
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile(mode="w+b") as captured:
        os.dup2(captured.fileno(), 2)
        try:
            yield
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            captured.seek(0)
            for line in captured.read().decode(errors="replace").splitlines():
                if not line.startswith("Fontconfig"):
                    print(line, file=sys.stderr)


def render_diagram(diagram, path, max_depth: int = 1) -> Path:
    """Render ``diagram`` to ``path`` (.svg or .png) with Graphviz's dot layout."""
    import pygraphviz

    path = Path(path)
    if path.suffix not in FORMATS:
        raise ValueError(f"{path}: the file name must end in .svg or .png")
    graph = pygraphviz.AGraph(string=diagram.GetGraphvizString(max_depth=max_depth))
    graph.graph_attr["rankdir"] = "LR"
    with _without_fontconfig_warnings():
        graph.draw(str(path), format=path.suffix[1:], prog="dot")
    return path


def diagram_svg(diagram, max_depth: int = 1) -> str:
    """The rendered SVG text, e.g. for ``IPython.display.SVG`` in a notebook."""
    import pygraphviz

    graph = pygraphviz.AGraph(string=diagram.GetGraphvizString(max_depth=max_depth))
    with _without_fontconfig_warnings():
        return graph.draw(format="svg", prog="dot").decode()
