"""The compiler: a Drake Diagram of scalar-generic LeafSystems compiled group by group into C++
SymbolicVectorSystems, wired as the Diagram is (``groups``), and symbolic Expressions evaluated on numpy
arrays (``vectorize``). It knows nothing of this project's systems: any LeafSystem that supports
``ToSymbolic`` compiles from its own equations."""

from .groups import CompiledGroups, LeafForm, compile_groups, leaf_form
from .vectorize import vectorize

__all__ = ["CompiledGroups", "LeafForm", "compile_groups", "leaf_form", "vectorize"]
