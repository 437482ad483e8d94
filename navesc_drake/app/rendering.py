"""Diagram graphs: ``Diagram.GetGraphvizString()`` rendered with pygraphviz (its wheel bundles Graphviz)."""

from __future__ import annotations

from pathlib import Path

__all__ = ["FORMATS", "diagram_svg", "render_diagram"]

FORMATS = (".svg", ".png")


def render_diagram(diagram, path, max_depth: int = 1) -> Path:
    """Render ``diagram`` to ``path`` (.svg or .png) with Graphviz's dot layout."""
    import pygraphviz

    path = Path(path)
    if path.suffix not in FORMATS:
        raise ValueError(f"{path}: the file name must end in .svg or .png")
    graph = pygraphviz.AGraph(string=diagram.GetGraphvizString(max_depth=max_depth))
    graph.graph_attr["rankdir"] = "LR"
    graph.draw(str(path), format=path.suffix[1:], prog="dot")
    return path


def diagram_svg(diagram, max_depth: int = 1) -> str:
    """The rendered SVG text, e.g. for ``IPython.display.SVG`` in a notebook."""
    import pygraphviz

    graph = pygraphviz.AGraph(string=diagram.GetGraphvizString(max_depth=max_depth))
    return graph.draw(format="svg", prog="dot").decode()
