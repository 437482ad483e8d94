# The paper's first experiment (Section V-A, Fig. SIM_01) with an attenuating dither: the same particle, world,
# source and gains; the dither's amplitude follows the low-passed mean square of the normalised measurement,
# so that the probe comes to rest at the source (model.attenuation).
name: particle_static_attenuating
description: Velocity-actuated particle, five known disc obstacles, static source at the origin, attenuating dither.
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
  alpha: 0.07               # paper: alpha = 0.07 (here the amplitude at the start and its cap)
  C: -10.0                  # paper: C_x = C_y = -10 (C < 0 descends)
  h: 20.0                   # paper: h = 20 rad/s
  loop: !Attenuating        # our choice: the attenuating dither (model.attenuation)
    alpha_min: 0.002        # our choice: the amplitude's floor [m], below the 5 mm the probe must end within
    kappa: 30.0             # our choice: a = alpha_min + kappa s reaches alpha at s = 2.3e-3 (|grad phi| ~ 1.1)
    rate: 0.5               # our choice: lambda [1/s], the amplitude's rate, slow beside omega
    lpf: 2.0                # our choice: omega_l [rad/s], the low-pass of nu^2 (its 2 omega ripple / 40)
    scaled: true            # our choice: demodulate nu = (alpha / a) e, the paper's averaged gain at every a
navigation:
  k: 6.0                    # paper: k = 6
start: [0.0, 2.5]           # paper: starting point (0, 2.5); the ESC centre p_hat(0)
duration: 150.0             # our choice: as particle_static
goal_tolerance: 0.05        # our choice: "reached" means |p_hat - p*| <= 5 cm at the end
log_period: 0.01            # our choice: 16 samples per dither period (2 pi / 40 s)
simulator:                  # our choice: as particle_static
  integration_scheme: runge_kutta5   # our choice: 5th-order explicit RK with error control
  accuracy: 1.0e-07               # our choice
  max_step_size: 0.02             # our choice: 1/8 of a dither period
  use_error_control: true         # our choice
