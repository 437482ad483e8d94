# The particle world of the paper's Section V-A with every obstacle unknown: the agent starts from k = 0
# (phi_0 = 0.1 f0 / (0.1 f0 + beta_0), the paper's unknown-world rule of its mecanum run) and adds each
# obstacle to its map when it comes within 0.5 m of it, k going up by one each time.
# Every value carries its origin: "paper" or "our choice" (the paper does not give it).
name: particle_unknown
description: Velocity-actuated particle, five unknown disc obstacles discovered by proximity, k from 0.
world:
  workspace:
    center: [0.0, 0.0]      # paper: a circled environment centred at the origin (centre implied by the figure)
    radius: 3.0             # paper: radius 3 m
  obstacles:                # paper: five round obstacles of radius 0.25 m; unknown to the agent (our choice)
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
  C: -50.0                  # our choice: with the paper's C = -10 the nearly flat phi of a nearly empty map
                            # (phi_0 ~ 0.4 to 1 over most of the disc) stalls the particle; -50 moves it
  h: 20.0                   # paper: h = 20 rad/s
navigation:
  k: 0.0                    # paper (mecanum run): k = 0 while no obstacle is known
  k0_weight: 0.1            # paper (mecanum run): phi_0 = 0.1 f0 / (0.1 f0 + beta_0); the +1 rule's
                            # story below is told with it (with w = 1 the centre stops at k = 2's spurious minimum)
  k_policy: !Increment {}   # paper: k goes up by one at every discovery
  inflation: 0.0            # our choice: a point robot, no guard
  bumpless: false           # our choice, measured: with the filter reset on, the +1 rule leaves k = 2 after
                            # the first two discoveries, phi then has a spurious minimum at (0.79, 1.96)
                            # (k_policy.local_minima finds it) and the ESC settles there (C = -40, -50 and
                            # -60 alike); with it off, the step of phi at the second discovery pushes the
                            # centre on; four obstacles are found (k = 4 at the end; (1.0, 0.7) never comes
                            # within range, at 0.86 m at the closest). particle_unknown_adaptive keeps
                            # the reset on and raises k by the adaptive check instead.
detection: !Proximity       # paper (omni run): an obstacle is detected when the robot gets close to it
  range: 0.5                # our choice: 0.5 m from the boundary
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
