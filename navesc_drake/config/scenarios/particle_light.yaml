# particle_static's world (the paper's Section V-A) with a light as the source: the agent reads an intensity
# y = I / (|p - p_s|^2 + floor) and inverts it, f0 = I / y - floor = |p - p_s|^2 (config.fields).
# Every value carries its origin: "paper" (Section V-A) or "our choice" (the paper does not give it).
name: particle_light
description: particle_static's world and gains; the source is a light, the agent measures its inverse-square intensity and inverts it.
world:
  workspace:
    center: [0.0, 0.0]      # paper: a circled environment centred at the origin (centre implied by the figure)
    radius: 3.0             # paper: radius 3 m
  obstacles:                # paper: five round obstacles of radius 0.25 m, all known to the agent
    - {center: [-1.0, 0.0], radius: 0.25, known: true}
    - {center: [-0.2, 1.2], radius: 0.25, known: true}
    - {center: [1.0, 0.7], radius: 0.25, known: true}
    - {center: [1.0, -1.0], radius: 0.25, known: true}
    - {center: [-0.5, -1.0], radius: 0.25, known: true}
source:
  position: [0.0, 0.0]      # paper: source at (0, 0)
  waypoints: []             # paper: static source
  speed: 0.0                # paper: static source
  start_time: 0.0           # our choice (unused for a static source)
  field: !InverseSquare    # our choice: a point light, its intensity falling with the squared distance
    intensity: 1.0          # our choice: I [intensity units m^2]
    floor: 0.01             # our choice: [m^2], the sensor's size: y = 100 I at the source
esc:
  omega: 40.0               # paper: omega = 40 rad/s
  alpha: 0.07               # paper: alpha = 0.07
  C: -10.0                  # paper: C_x = C_y = -10 (C < 0 descends)
  h: 20.0                   # paper: h = 20 rad/s
navigation:
  k: 6.0                    # paper: k = 6
start: [0.0, 2.5]           # paper: starting point (0, 2.5); the ESC centre p_hat(0)
duration: 150.0             # our choice: long enough to settle
goal_tolerance: 0.05        # our choice: "reached" means |p_hat - p*| <= 5 cm at the end
log_period: 0.01            # our choice: 16 samples per dither period (2 pi / 40 s)
simulator:                  # our choice: measured so that the path agrees with a tight scipy solve to < 1 cm
  integration_scheme: runge_kutta5   # our choice: 5th-order explicit RK with error control
  accuracy: 1.0e-07               # our choice
  max_step_size: 0.02             # our choice: 1/8 of a dither period
  use_error_control: true         # our choice
