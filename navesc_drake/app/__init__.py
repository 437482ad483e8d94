"""Applications: the ``navesc`` command line, sweep execution, figures, diagram rendering, progress and
all-or-nothing output folders."""
