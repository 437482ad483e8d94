"""Plants: the velocity-actuated particle, the holonomic wheeled base and its tracking controller, the
differential drive and its offset-point controller, the quadrotor's tracker."""

__all__: list[str] = []  # the modules are the API: import from them
