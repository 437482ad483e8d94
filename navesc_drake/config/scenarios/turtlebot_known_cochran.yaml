# The paper's known five-obstacle world with a TurtleBot3 Burger driven by the unicycle turn-rate seeker of
# Cochran and Krstic (2009): v = V, Omega = a omega cos(omega t) + C xi sin(omega t), xi the washed-out phi of
# the known map. It converges not to the source but to a ring about it (model.unicycle_seeking).
# Every value carries its origin: "paper" or "our choice" (a TurtleBot3 value: our choice of robot, its spec).
name: turtlebot_known_cochran
description: TurtleBot3 Burger driven by the turn-rate seeker (Cochran, Krstic 2009) through phi, five known disc obstacles; it ends on a ring about the source.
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
  omega: 5.0                # our choice: omega tau = 0.25 for the wheels' 0.05 s lag
  alpha: 0.02               # our choice: not read by this loop (its dither is the heading's, esc.loop.amplitude)
  C: -1000.0                # our choice: the ring's radius sqrt(V J0(a) / (|C| a R_eff H / 2)) = 0.29 m for phi's
                            # curvature H = 0.092 at the source
  h: 0.5                    # our choice: the washout well below omega
  loop: !TurnRate           # our choice: Cochran and Krstic's seeker, the forward speed constant, the turn rate tuned
    speed: 0.06             # our choice: V = 0.06 m/s, with the turn's 0.08 |Omega| m/s mostly within 0.22 m/s
    amplitude: 0.2          # our choice: the heading dither 0.2 rad, its turn rate a omega = 1 rad/s
    measure: phi            # paper: the navigation function of the agent's map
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
  sensor_offset: 0.08       # our choice: the sensor 8 cm ahead of the axle, the lever the turn-rate seeker needs
  heading_deg: 0.0          # our choice: facing the source at t = 0
  footprint: !Circle        # our choice: a disc about the axle
    radius: 0.105           # our choice: the TurtleBot3 navigation configuration's robot_radius 0.105 m
start: [2.0, 6.0]           # paper: the starting point (2.0, 6.0)
duration: 600.0             # our choice: measured, on its ring from about 300 s
goal_tolerance: 0.4         # our choice: within the ring (predicted 0.29 m) and its wobble: the law has a ring, not a point
waive_theorem_assumptions: true # our choice: not the particle's theorem's loop
log_period: 0.05            # our choice: 25 samples per dither period
simulator:                  # our choice
  integration_scheme: runge_kutta3   # our choice: the pose and wheel speeds are the robot's continuous states
  accuracy: 1.0e-04                  # our choice: measured, the final position within 1e-7 m of RK5 at 1e-6
  max_step_size: 0.005               # our choice: as turtlebot_known_zhang's (a saturated wheel within the accuracy)
  use_error_control: true            # our choice
