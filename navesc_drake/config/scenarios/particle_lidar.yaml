# The particle world of the paper's Section V-A, every obstacle unknown and mapped from a simulated
# 2-D lidar: each obstacle is fitted (algebraic circle fit) from its hits and refined as hits arrive.
# Every value carries its origin: "paper" or "our choice" (the paper does not give it).
name: particle_lidar
description: Velocity-actuated particle, five unknown disc obstacles mapped by a simulated lidar.
world:
  workspace:
    center: [0.0, 0.0]      # paper: a circled environment centred at the origin (centre implied by the figure)
    radius: 3.0             # paper: radius 3 m
  obstacles:                # paper: five round obstacles of radius 0.25 m, unknown to the agent (our choice)
    - {center: [-1.0, 0.0], radius: 0.25, known: false}
    - {center: [-0.2, 1.2], radius: 0.25, known: false}
    - {center: [1.0, 0.7], radius: 0.25, known: false}
    - {center: [1.0, -1.0], radius: 0.25, known: false}
    - {center: [-0.5, -1.0], radius: 0.25, known: false}
source:
  q: [1.0, 1.0]             # paper: q_x = q_y = 1.0
  position: [0.0, 0.0]      # paper: source at (0, 0)
  waypoints: []             # paper: static source
  speed: 0.0                # paper: static source
  start_time: 0.0           # our choice (unused for a static source)
esc:
  omega: 40.0               # paper: omega = 40 rad/s
  alpha: 0.07               # paper: alpha = 0.07
  C: -50.0                  # our choice: as particle_unknown, the nearly empty map's flat phi needs a larger gain
  h: 20.0                   # paper: h = 20 rad/s
navigation:
  k: 0.0                    # paper (mecanum run): k = 0 while no obstacle is known
  k0_weight: 0.1            # paper (mecanum run): phi_0 = 0.1 f0 / (0.1 f0 + beta_0), as in
                            # particle_lidar_ellipses (where with w = 1 the faster particle meets an
                            # obstacle the noisy lidar has not yet fitted)
  k_policy: !Adaptive       # our choice: the smallest k with no spurious minimum and k >= n + 1 (k_policy.py)
    k_max: 30               # our choice
    k_above_obstacles: true # our choice: below n + 1, phi is a plateau beyond the n mapped obstacles
  inflation: 0.05           # our choice: a 5 cm guard around every fitted obstacle
  bumpless: true            # our choice: the filter does not see the jump of phi at a map update
detection: !Lidar           # our choice: the paper's MPO-500 carries 2-D laser scanners; its runs use a table
  beams: 180                # our choice: 2 degrees between beams
  max_range: 1.5            # our choice
  rate: 10.0                # our choice: scans per second
  noise_std: 0.0            # our choice: noise-free ranges
  seed: 0                   # our choice
  min_hits: 8               # our choice: hits on an obstacle before it enters the map
  fit: circle               # our choice: the world's obstacles are discs

start: [0.0, 2.5]           # paper: starting point (0, 2.5); the ESC centre p_hat(0)
duration: 150.0             # our choice: long enough to settle
goal_tolerance: 0.05        # our choice: "reached" means |p_hat - p*| <= 5 cm at the end
waive_theorem_assumptions: true # our choice: C = -50 breaks |C| <= h/2 on purpose (see esc.C)
log_period: 0.01            # our choice: 16 samples per dither period (2 pi / 40 s)
simulator:                  # our choice: measured so that the path agrees with a tight scipy solve to < 1 cm
  integration_scheme: runge_kutta5   # our choice: 5th-order explicit RK with error control
  accuracy: 1.0e-07               # our choice
  max_step_size: 0.02             # our choice: 1/8 of a dither period
  use_error_control: true         # our choice
