# The paper's moving-source run (Section V-A, Fig. SIM_02): the particle world of particle_static,
# the source static for 10 s, then moving at 0.2 m/s until it stops at (-0.47, 0.38).
# Every value carries its origin: "paper" (Section V-A) or "our choice" (the paper does not give it).
name: particle_moving
description: Velocity-actuated particle, five known disc obstacles, source moving at 0.2 m/s for 72 s from t = 10 s.
world:
  workspace:
    center: [0.0, 0.0]      # paper: a circled environment centred at the origin
    radius: 3.0             # paper: radius 3 m
  obstacles:                # paper: five round obstacles of radius 0.25 m, all known to the agent
    - {center: [-1.0, 0.0], radius: 0.25, known: true}
    - {center: [-0.2, 1.2], radius: 0.25, known: true}
    - {center: [1.0, 0.7], radius: 0.25, known: true}
    - {center: [1.0, -1.0], radius: 0.25, known: true}
    - {center: [-0.5, -1.0], radius: 0.25, known: true}
source:
  q: [1.0, 1.0]             # paper: q_x = q_y = 1.0
  position: [0.0, 0.0]      # paper: the source starts at (0, 0)
  # our choice: the paper draws the path but does not give it. From (0, 0) out to a circle of radius 0.45 m
  # about (0.1, 0) (a 24-gon), four and a half turns clockwise through the free space between the five
  # obstacles (0.40 m from the nearest), then out to the paper's final position (-0.47, 0.38): 14.4 m,
  # 71.8 s of motion at 0.2 m/s. It stays where phi is steep (the averaged rate there is about 0.3 1/s); on
  # the outer ring, r > 1.8 m, phi is three times flatter and the lag would grow past 1 m.
  waypoints: [              # our choice (above); the last, (-0.47, 0.38): paper
    [0.1000, 0.4500], [0.2165, 0.4347], [0.3250, 0.3897], [0.4182, 0.3182], [0.4897, 0.2250], [0.5347, 0.1165],  # our choice
    [0.5500, 0.0000], [0.5347, -0.1165], [0.4897, -0.2250], [0.4182, -0.3182], [0.3250, -0.3897], [0.2165, -0.4347],  # our choice
    [0.1000, -0.4500], [-0.0165, -0.4347], [-0.1250, -0.3897], [-0.2182, -0.3182], [-0.2897, -0.2250], [-0.3347, -0.1165],  # our choice
    [-0.3500, -0.0000], [-0.3347, 0.1165], [-0.2897, 0.2250], [-0.2182, 0.3182], [-0.1250, 0.3897], [-0.0165, 0.4347],  # our choice
    [0.1000, 0.4500], [0.2165, 0.4347], [0.3250, 0.3897], [0.4182, 0.3182], [0.4897, 0.2250], [0.5347, 0.1165],  # our choice
    [0.5500, 0.0000], [0.5347, -0.1165], [0.4897, -0.2250], [0.4182, -0.3182], [0.3250, -0.3897], [0.2165, -0.4347],  # our choice
    [0.1000, -0.4500], [-0.0165, -0.4347], [-0.1250, -0.3897], [-0.2182, -0.3182], [-0.2897, -0.2250], [-0.3347, -0.1165],  # our choice
    [-0.3500, -0.0000], [-0.3347, 0.1165], [-0.2897, 0.2250], [-0.2182, 0.3182], [-0.1250, 0.3897], [-0.0165, 0.4347],  # our choice
    [0.1000, 0.4500], [0.2165, 0.4347], [0.3250, 0.3897], [0.4182, 0.3182], [0.4897, 0.2250], [0.5347, 0.1165],  # our choice
    [0.5500, 0.0000], [0.5347, -0.1165], [0.4897, -0.2250], [0.4182, -0.3182], [0.3250, -0.3897], [0.2165, -0.4347],  # our choice
    [0.1000, -0.4500], [-0.0165, -0.4347], [-0.1250, -0.3897], [-0.2182, -0.3182], [-0.2897, -0.2250], [-0.3347, -0.1165],  # our choice
    [-0.3500, -0.0000], [-0.3347, 0.1165], [-0.2897, 0.2250], [-0.2182, 0.3182], [-0.1250, 0.3897], [-0.0165, 0.4347],  # our choice
    [0.1000, 0.4500], [0.2165, 0.4347], [0.3250, 0.3897], [0.4182, 0.3182], [0.4897, 0.2250], [0.5347, 0.1165],  # our choice
    [0.5500, 0.0000], [0.5347, -0.1165], [0.4897, -0.2250], [0.4182, -0.3182], [0.3250, -0.3897], [0.2165, -0.4347],  # our choice
    [0.1000, -0.4500], [-0.0165, -0.4347], [-0.1250, -0.3897], [-0.2182, -0.3182], [-0.2897, -0.2250], [-0.3347, -0.1165],  # our choice
    [-0.3500, -0.0000], [-0.3347, 0.1165], [-0.2897, 0.2250], [-0.2182, 0.3182], [-0.1250, 0.3897], [-0.0165, 0.4347],  # our choice
    [0.1000, 0.4500], [0.2165, 0.4347], [0.3250, 0.3897], [0.4182, 0.3182], [0.4897, 0.2250], [0.5347, 0.1165],  # our choice
    [0.5500, 0.0000], [0.5347, -0.1165], [0.4897, -0.2250], [0.4182, -0.3182], [0.3250, -0.3897], [0.2165, -0.4347],  # our choice
    [0.1000, -0.4500], [-0.0165, -0.4347], [-0.1250, -0.3897], [-0.2182, -0.3182], [-0.2897, -0.2250], [-0.3347, -0.1165],  # our choice
    [-0.3500, -0.0000], [-0.3347, 0.1165], [-0.2897, 0.2250], [-0.2731, 0.2516], [-0.4700, 0.3800]  # our choice
  ]
  speed: 0.2                # paper: v_l = 0.2 m/s
  start_time: 10.0          # paper: static for the first 10 s
esc:
  omega: 40.0               # paper: omega = 40 rad/s
  alpha: 0.07               # paper: alpha = 0.07
  C: -10.0                  # paper: C_x = C_y = -10 (C < 0 descends)
  h: 20.0                   # paper: h = 20 rad/s
navigation:
  k: 6.0                    # paper: k = 6
start: [0.0, 2.5]           # paper: starting point (0, 2.5)
duration: 150.0             # our choice: long enough to converge on the final source position
goal_tolerance: 0.05        # our choice: "reached" means within 5 cm of the final source position
log_period: 0.01            # our choice: 16 samples per dither period (2 pi / 40 s)
simulator:                  # our choice, as in particle_static
  integration_scheme: runge_kutta5   # our choice: 5th-order explicit RK with error control
  accuracy: 1.0e-07               # our choice
  max_step_size: 0.02             # our choice: 1/8 of a dither period
  use_error_control: true         # our choice
