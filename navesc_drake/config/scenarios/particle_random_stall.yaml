# A seeded random world where the paper's loop stalls: seed 5 of navesc_drake.config.random_worlds (the sweep's
# generator: workspace radius 3 m, five obstacles of radius 0.15-0.35 m, start on the circle r = 2.3 m,
# source in the central 2 m square), coordinates rounded to the millimetre. |grad phi| = 1.5e-3 at the start.
# Gains and settings: the paper's particle run (Section V-A).
name: particle_random_stall
description: "A random world where the paper's loop stalls, |grad phi| ~ 1e-3 at the start."
world:
  workspace:
    center: [0.0, 0.0]      # paper: the particle workspace, centred at the origin
    radius: 3.0             # paper: radius 3 m (also the random-world generator's)
  obstacles:                # our choice: seed 5 of the random-world generator, rounded to 1 mm
    - {center: [-0.465, 0.418], radius: 0.207, known: true}
    - {center: [0.200, 2.050], radius: 0.350, known: true}
    - {center: [2.104, -1.576], radius: 0.237, known: true}
    - {center: [-1.615, 0.071], radius: 0.319, known: true}
    - {center: [-0.606, -0.221], radius: 0.285, known: true}
source:
  q: [1.0, 1.0]             # paper: q_x = q_y = 1.0
  position: [0.610, 0.616]  # our choice: seed 5 of the generator
  waypoints: []             # our choice: static source
  speed: 0.0                # our choice: static source
  start_time: 0.0           # our choice (unused for a static source)
esc:
  omega: 40.0               # paper: omega = 40 rad/s
  alpha: 0.07               # paper: alpha = 0.07
  C: -10.0                  # paper: C_x = C_y = -10 (C < 0 descends)
  h: 20.0                   # paper: h = 20 rad/s
  loop: !Paper {}           # the paper's loop (the default)
navigation:
  k: 6.0                    # paper: k = 6
start: [-2.289, -0.221]     # our choice: seed 5 of the generator (on the circle r = 2.3 m)
duration: 200.0             # our choice: the random-world sweep's horizon
goal_tolerance: 0.05        # our choice: "reached" means |p_hat - p*| <= 5 cm at the end
log_period: 0.01            # our choice: 16 samples per dither period (2 pi / 40 s)
simulator:                  # our choice: measured so that the path agrees with a tight scipy solve to < 1 cm
  integration_scheme: runge_kutta5   # our choice: 5th-order explicit RK with error control
  accuracy: 1.0e-07               # our choice
  max_step_size: 0.02             # our choice: 1/8 of a dither period
  use_error_control: true         # our choice
