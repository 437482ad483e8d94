"""Plants: the velocity-actuated particle, the holonomic wheeled base and its tracking controller, the
differential drive and its offset-point controller, the quadrotor's tracker."""
