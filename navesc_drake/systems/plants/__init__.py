"""Plants: the velocity-actuated particle, the holonomic wheeled base and its tracking controller."""
