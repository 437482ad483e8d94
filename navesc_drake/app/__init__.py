"""Applications: the ``navesc`` command line, sweep execution, figures, diagram rendering, progress and
all-or-nothing output folders."""

__all__: list[str] = []  # the modules are the API: import from them
