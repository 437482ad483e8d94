"""Sensing: the source sensor and the sensor models on its measurement (sample-and-hold, quantiser, dropout,
latency), the navigation function and its log barrier, the online map, the collision monitor."""

__all__: list[str] = []  # the modules are the API: import from them
