# The paper's second experiment, third run (Section V-B, Figs. GAZEBO_KNOWNOT and KNOWNOT_LS): no obstacle
# known, k = 0 (phi_0 = 0.1 f0 / (0.1 f0 + beta_0)) and k + 1 at every discovery.
# Every value carries its origin: "paper" (Section V-B) or "our choice"; "our choice" marks the
# geometric choices that the paper leaves unstated (said field by field below).
name: mecanum_unknown
description: MPO-500 (mecanum), no obstacle known, k from 0 by the paper's +1 rule.
world:
  workspace:
    center: [7.0, 6.0]      # our choice: the paper gives only the radius; we centre it on the obstacles
    radius: 7.0             # paper: a circled environment with radius 7 m
  obstacles:                # paper: (x, y, r)
    - {center: [4.5, 6.0], radius: 0.35, known: false}  # paper: unknown a priori
    - {center: [6.5, 3.0], radius: 0.7, known: false}  # paper: unknown a priori
    - {center: [6.0, 8.5], radius: 0.7, known: false}   # paper: unknown a priori
    - {center: [10.5, 7.5], radius: 0.35, known: false}  # paper: unknown a priori
    - {center: [11.0, 4.0], radius: 0.35, known: false}  # paper: unknown a priori
source:
  q: [1.0, 1.0]             # paper: q_x = q_y = 1.0
  position: [7.0, 6.0]      # our choice: "mid-field", the workspace centre
  waypoints: []             # paper: static source
  speed: 0.0                # paper: static source
  start_time: 0.0           # our choice (unused)
esc:
  omega: 7.853981633974483  # paper: omega = 2.5 pi rad/s
  alpha: 0.15               # paper: alpha = 0.15
  C: -200.0                 # paper: C_x = C_y = -200 (violates Theorem 1's |C| << h, as the paper says)
  h: 3.9269908169872414     # paper: h = omega / 2
  loop: !Paper {}           # our choice: the continuous ESC (it reaches the source at 122 s); the paper
                            # discretises at omega_s = 10 omega: mecanum_unknown_sampled, which needs 161 s
navigation:
  k: 0.0                    # paper: k starts equal to zero
  k0_weight: 0.1            # paper: phi_0 = 0.1 f0 / (0.1 f0 + beta_0) while k = 0
  k_policy: !Increment {}   # paper: k is incremented by one when a new obstacle is detected
  inflation: 0.594          # our choice: obstacles inflated by the MPO-500's half-diagonal (986 x 662 mm)
  bumpless: true            # our choice: the filter does not see the jump of phi at a map update
detection: !Proximity       # paper: "when a new obstacle is found, the NF is updated"; how is not given
  range: 1.5                # our choice: 1.5 m from the real boundary to the robot's centre
robot: !Mecanum             # paper: Neobotix MPO-500
  tracking_gain: 4.0        # our choice: v = v_ref + 4 (q_ref - q)
                            # (measured: with 0, feed-forward only as a cmd_vel node, no robot run
                            # here reaches the source: the robot lags its probe and the ESC loses the gradient)
  linear_limit: 0.8         # paper: the maximum linear speed was limited to 0.8 m/s
                            # applied to the speed |v| (our choice: the paper's table gives 0.8 m/s for
                            # v_x and v_y; per axis would allow 1.13 m/s diagonally, beyond the MPO-500's
                            # published 0.9 m/s top speed)
  time_constant: 0.05       # our choice: the wheel motors' first-order time constant
  heading_deg: 0.0          # our choice: the heading held
  anti_windup: true         # our choice: the ESC centre no faster than 0.8 m/s
                            # (the paper has none; measured: without it the continuous loop still reaches (footprint clearance 0.171 m instead of 0.623 m))
  footprint: !Rectangle     # paper: Table II
    length: 0.986           # paper: 986 mm
    width: 0.662            # paper: 662 mm
start: [2.0, 6.0]           # paper: the starting point (2.0, 6.0)
duration: 150.0             # our choice: long enough for the run to settle
goal_tolerance: 0.2         # our choice: the ESC centre within 0.2 m of the source
waive_theorem_assumptions: true # paper: its robot gains (C = -200, h = omega/2) break |C| << h on purpose
log_period: 0.02            # our choice: 4 samples per ESC sample (T_s = 0.08 s)
simulator:                  # our choice
  integration_scheme: runge_kutta3   # our choice: the pose and wheel speeds are the only continuous states
  accuracy: 1.0e-04                  # our choice: 0.1 mm over a 0.08 s ESC sample
  max_step_size: 0.02                # our choice: a quarter of an ESC sample
  use_error_control: true            # our choice
