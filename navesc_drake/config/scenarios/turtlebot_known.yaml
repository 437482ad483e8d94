# The paper's known five-obstacle world (Section V-B, as mecanum_known) for a non-holonomic robot: the
# ROBOTIS TurtleBot3 Burger, a differential drive, its point 0.08 m ahead of the axle steered onto the
# paper's ESC reference by feedback linearisation. The paper's dither (omega = 40 rad/s for the particle,
# 2.5 pi rad/s for the MPO-500) is beyond a 0.22 m/s robot: omega and alpha are chosen for it.
# Every value carries its origin: "paper" or "our choice" (a TurtleBot3 value: our choice of robot, its spec).
name: turtlebot_known
description: TurtleBot3 Burger (differential drive, offset-point control), five known disc obstacles.
world:
  workspace:
    center: [7.0, 6.0]      # our choice: the paper gives only the radius; we centre it on the obstacles
    radius: 7.0             # paper: a circled environment with radius 7 m
  obstacles:                # paper: (x, y, r)
    - {center: [4.5, 6.0], radius: 0.35, known: true}
    - {center: [6.5, 3.0], radius: 0.7, known: true}
    - {center: [6.0, 8.5], radius: 0.7, known: true}
    - {center: [10.5, 7.5], radius: 0.35, known: true}
    - {center: [11.0, 4.0], radius: 0.35, known: true}
source:
  q: [1.0, 1.0]             # paper: q_x = q_y = 1.0
  position: [7.0, 6.0]      # our choice: "mid-field", the workspace centre
  waypoints: []             # paper: static source
  speed: 0.0                # paper: static source
  start_time: 0.0           # our choice (unused)
esc:
  omega: 1.0               # our choice: the paper's 40 rad/s (particle) or 2.5 pi (MPO-500) is beyond a 0.22 m/s robot;
                            # at 1 rad/s the dither turns it at 1 rad/s (35 % of its 2.84), and its axle circles
                            # at sqrt(alpha^2 - b^2) = 0.06 m with the outer wheel at 4.2 rad/s (64 % of 6.67)
  alpha: 0.1                # our choice: alpha omega = 0.1 m/s, 45 % of the 0.22 m/s limit (the rest for the
                            # centre's motion); alpha > b = 0.08 m, or the steered point cannot circle at all
  C: -100.0                 # our choice: measured, -40 reaches the known world at 132 s but not the unknown one
                            # (k = 0 there makes the gradient at the start small); -100 reaches both
  h: 0.5                    # our choice: h = omega / 2, as the paper's MPO-500 runs
  loop: !Paper {}           # our choice: the continuous ESC
navigation:
  k: 5.0                    # paper: k = 5
  k_policy: !Fixed {}       # paper: k = 5 in the known runs
  inflation: 0.105          # our choice: obstacles inflated by the Burger's footprint radius
  bumpless: true            # our choice (no map update happens here)
robot: !Unicycle            # our choice: the ROBOTIS TurtleBot3 Burger, a differential drive
  wheel_radius: 0.033       # our choice: the TurtleBot3 Burger spec, 33 mm
  track: 0.160              # our choice: the TurtleBot3 Burger spec, 160 mm between the wheels
  max_speed: 0.22           # our choice: the TurtleBot3 Burger spec, 0.22 m/s
  max_turn_rate: 2.84       # our choice: the TurtleBot3 Burger spec, 2.84 rad/s (the wheel limit 6.67 rad/s the speed implies turns it at 2.75)
  time_constant: 0.05       # our choice: the wheel motors' first-order time constant
  offset: 0.08              # our choice: the steered point 8 cm ahead of the axle
  sensor_offset: 0.08       # our choice: the sensor on the steered point
  tracking_gain: 4.0        # our choice: u = v_ref + 4 (q_ref - q_b), as the holonomic bases'
  heading_deg: 0.0          # our choice: along the dither's velocity at t = 0
  anti_windup: true         # our choice: the ESC centre no faster than 0.22 m/s (measured: without it the
                            # robot never reaches: 4.87 m from the source at 250 s, the centre outrunning it)
  footprint: !Circle        # our choice: a disc about the axle
    radius: 0.105           # our choice: the TurtleBot3 navigation configuration's robot_radius 0.105 m
start: [2.0, 6.0]           # paper: the starting point (2.0, 6.0)
duration: 250.0           # our choice: long enough for the run to settle
goal_tolerance: 0.105       # our choice: the ESC centre within the footprint's radius of the source
waive_theorem_assumptions: true # our choice: the robot's gains (|C| = 100 >> h = 0.5) break |C| << h, as the paper's
log_period: 0.05            # our choice: 126 samples per dither period
simulator:                  # our choice
  integration_scheme: runge_kutta3   # our choice: the pose and wheel speeds are the robot's continuous states
  accuracy: 1.0e-04                  # our choice: measured, the final position within 1e-7 m of RK5 at 1e-6
  max_step_size: 0.025               # our choice: half the wheel lag; at 0.1 s RK3 steps overshoot a saturated
                                     # wheel by 3e-4 of its limit, at 0.025 s by 5e-6
  use_error_control: true            # our choice
