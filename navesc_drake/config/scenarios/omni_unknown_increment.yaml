# The paper's third experiment (Section V-C, Fig. Fig_pract): the triple-omniwheel robot in the loop, no
# obstacle known a priori, each detected when the robot gets close (the paper's table of positions), the
# ESC discretised at omega_s = 10 omega. The paper's +1 rule leaves k too small for a navigation function
# in this world (k = 3 after the three inner obstacles has a spurious minimum near (0.47, +-1.0) with the
# obstacles inflated by 0.2 m). This run keeps the paper's rule and shows where it stops; omni_unknown
# runs the adaptive policy instead.
# Every value carries its origin: "paper" (Section V-C) or "our choice"; "our choice" marks the
# geometric choices that the paper leaves unstated (said field by field below).
name: omni_unknown_increment
description: As omni_unknown with the paper's +1 rule for k, which stops at a spurious minimum of k = 3.
world:
  workspace:
    center: [1.5, 0.0]      # our choice: the paper gives only the radius
    radius: 2.2             # paper: a circled environment with radius 2.2 m
  obstacles:                # paper: five round obstacles of radius 0.13 m
    - {center: [1.0, 0.0], radius: 0.13, known: false}    # paper: unknown a priori
    - {center: [1.5, 1.0], radius: 0.13, known: false}    # paper: unknown a priori
    - {center: [1.5, -1.0], radius: 0.13, known: false}   # paper: unknown a priori
    - {center: [2.5, 0.75], radius: 0.13, known: false}   # paper: unknown a priori
    - {center: [2.5, -0.75], radius: 0.13, known: false}  # paper: unknown a priori
source:
  q: [1.0, 1.0]             # paper: the potential of Eq. (J); q as in the other runs (our choice)
  position: [2.0, 0.0]      # our choice: the source at (2, 0)
  waypoints: []             # paper: static source
  speed: 0.0                # paper: static source
  start_time: 0.0           # our choice (unused)
esc:
  omega: 7.853981633974483  # paper: omega = 2.5 pi rad/s
  alpha: 0.15               # paper: alpha = 0.15
  C: -20.0                  # paper: C_x = C_y = -20
  h: 3.9269908169872414     # paper: h = omega / 2
  loop: !Sampled {sample_ratio: 10.0} # paper: the ESC discretised at omega_s = 10 omega
navigation:
  k: 0.0                    # our choice: from k = 0 as in the paper's unknown mecanum run
  k0_weight: 0.1            # paper (mecanum run): phi_0 = 0.1 f0 / (0.1 f0 + beta_0) while k = 0
  k_policy: !Increment {}   # paper: k is incremented by one when a new obstacle is detected
  inflation: 0.2            # our choice: obstacles inflated by the robot's radius, 0.2 m
  bumpless: true            # our choice: the filter does not see the jump of phi at a map update
detection: !Proximity       # paper: detected when the robot gets close to an obstacle
  range: 0.5                # our choice: 0.5 m from the real boundary to the robot's centre
robot: !Omni                # paper: the triple-omniwheel robot (Table III)
  tracking_gain: 4.0        # our choice: v = v_ref + 4 (q_ref - q)
                            # (measured: with 0, feed-forward only as a cmd_vel node, no robot run
                            # here reaches the source: the robot lags its probe and the ESC loses the gradient)
  linear_limit: 0.6         # paper: |v_x|, |v_y| <= 0.6 m/s
  time_constant: 0.05       # our choice: the wheel motors' first-order time constant
  heading_deg: 0.0          # paper: angular speed 0 (heading held)
  anti_windup: true         # our choice: the ESC centre no faster than 0.6 m/s
                            # (the paper has none; measured: without it the run stops at the same k = 3 minimum; kept as in omni_unknown)
  footprint: !Circle        # our choice: the robot as a disc
    radius: 0.2             # our choice: 0.2 m
start: [0.0, 0.0]           # our choice: the start at (0, 0)
duration: 200.0             # our choice: long enough for the run to settle
goal_tolerance: 0.2         # our choice: the ESC centre within 0.2 m of the source
waive_theorem_assumptions: true # paper: its robot gains (C = -20, h = omega/2) break |C| << h on purpose
log_period: 0.02            # our choice: 4 samples per ESC sample (T_s = 0.08 s)
simulator:                  # our choice
  integration_scheme: runge_kutta5   # our choice: between samples the command is held and the motion smooth;
                                     # measured: 27,546 steps and 226,604 evaluations, RK3 at 1e-4 103,408 and 316,815;
                                     # both end within 2e-7 m of RK5 at 1e-10
  accuracy: 1.0e-06                  # our choice: measured, the robot stays within 1.3e-5 m of RK5 at 1e-10
                                     # all along the run (RK3 at 1e-4: 3.8e-6 m)
                                     # (the discovery times shift)
  max_step_size: 0.02                # our choice: a quarter of an ESC sample
  use_error_control: true            # our choice
