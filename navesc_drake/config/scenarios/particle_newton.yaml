# The paper's first experiment (Section V-A, Fig. SIM_01) under the Newton-based ESC (Ghaffari, Krstic, Nesic 2012):
# the same particle, world and source; the loop estimates the Hessian and its inverse (model.newton).
# Every value carries its origin: "paper" (Section V-A) or "our choice" (the paper does not give it).
name: particle_newton
description: Velocity-actuated particle, five known disc obstacles, static source at the origin, Newton-based ESC.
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
  q: [1.0, 1.0]             # paper: q_x = q_y = 1.0
  position: [0.0, 0.0]      # paper: source at (0, 0)
  waypoints: []             # paper: static source
  speed: 0.0                # paper: static source
  start_time: 0.0           # our choice (unused for a static source)
esc:
  omega: 40.0               # paper: omega = 40 rad/s
  alpha: 0.07               # paper: alpha = 0.07
  h: 20.0                   # paper: h = 20 rad/s
  C: -10.0                  # paper: C = -10 (unused by the Newton loop)
  loop: !Newton             # our choice: the Newton-based loop of Ghaffari, Krstic, Nesic (2012): G = M e, H^ = N e, Gamma' = omega_r (Gamma - Gamma H^ Gamma), p_hat' = -K Gamma G
    K: 0.5                  # our choice: the averaged rate e' = -K e [1/s]
    omega_r: 0.2            # our choice: the Riccati filter's rate [rad/s]
    gamma0: 0.5             # our choice: Gamma(0) = gamma0 I
    max_speed: 0.5          # our choice: the cap on |p_hat'| [m/s] (inactive near the source)
    phi_on: 0.02            # our choice: the Riccati filter fully on for y <= phi_on (about 0.2 m from the source)
    phi_off: 0.05           # our choice: off for y >= phi_off (Gamma = gamma0 I, a gradient descent)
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
