"""Analysis: linearisation of the averaged model, Floquet exponents of the true loop, how far the true
loop is from its average, the true gradient flow, and the work-precision benchmark."""

__all__: list[str] = []  # the modules are the API: import from them
