# particle_static's world (the paper's Section V-A) with a gas leak as the source, carried by a wind from the source
# towards the start: the agent reads a concentration y = Q / (4 pi K r_e) exp(-a (r_e - s)) + b (the steady
# advection-diffusion plume) and takes f0 = d0^2 ((Y / (y - b))^2 - 1), ~ |p - p_s|^2 downwind (config.fields).
# Every value carries its origin: "paper" (Section V-A) or "our choice" (the paper does not give it).
name: particle_plume
description: particle_static's world and gains; the agent measures a gas plume carried by a 1 m/s wind from the source towards the start.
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
  field: !Plume             # our choice: a gas leak in a steady wind
    rate: 1.0               # our choice: release rate Q [units/s] (y is proportional to it; the agent's f0 is not)
    diffusivity: 0.5        # our choice: eddy diffusivity K [m^2/s]
    wind: [0.0, 1.0]        # our choice: 1 m/s from the source towards the start (the start is downwind)
    size: 0.1               # our choice: the source's size d0 [m], the smoothing at the source
    floor: 1.0e-6           # our choice: background concentration b [units/m^3]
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
