# The paper's known five-obstacle world with a TurtleBot3 Burger driven not by the paper's holonomic loop
# but by the unicycle forward-speed seeker of Zhang, Arnold, Ghods, Siranosian, Krstic (2007): v = C e sin(omega t)
# + alpha omega cos(omega t), Omega = omega0, from the navigation function phi of the known map.
# Every value carries its origin: "paper" or "our choice" (a TurtleBot3 value: our choice of robot, its spec).
name: turtlebot_known_zhang
description: TurtleBot3 Burger driven by the forward-speed seeker (Zhang et al. 2007) through phi, five known disc obstacles.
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
  omega: 4.0                # our choice: omega tau = 0.2 for the wheels' 0.05 s lag, and omega / omega0 a whole number
  alpha: 0.02               # our choice: the dither's speed alpha omega = 0.08 m/s, 36 % of the 0.22 m/s limit
  C: -400.0                 # our choice: measured, -80 and -300 are 3.2 m and 0.9 m short at 250 s; the peaks of
                            # C e sin(omega t) then exceed the wheels' limit and the plant scales them down
  h: 0.5                    # our choice: the washout well below omega
  loop: !ForwardSpeed       # our choice: Zhang et al. 2007's forward-speed seeker, commanding the twist itself
    omega0: 1.0             # our choice: the constant turn rate (0.08 m/s of each wheel's 0.22 m/s)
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
  sensor_offset: 0.0        # our choice: the sensor on the axle (no ring: the averaged centre converges to the source)
  heading_deg: 0.0          # our choice: facing the source at t = 0
  footprint: !Circle        # our choice: a disc about the axle
    radius: 0.105           # our choice: the TurtleBot3 navigation configuration's robot_radius 0.105 m
start: [2.0, 6.0]           # paper: the starting point (2.0, 6.0)
duration: 400.0             # our choice: measured, it reaches at 291 s
goal_tolerance: 0.105       # our choice: the ESC centre within the footprint's radius of the source
waive_theorem_assumptions: true # our choice: the robot's gains (|C| = 400 >> h = 0.5) break |C| << h, as turtlebot_known's
log_period: 0.05            # our choice: 31 samples per dither period
simulator:                  # our choice
  integration_scheme: runge_kutta3   # our choice: the pose and wheel speeds are the robot's continuous states
  accuracy: 1.0e-04                  # our choice: measured, the final position within 1e-7 m of RK5 at 1e-6
  max_step_size: 0.005               # our choice: measured, RK3 steps of 0.025 s (0.01 s) overshoot a saturated
                                     # wheel by 1.5e-4 (7e-4) of its limit, beyond the accuracy; 0.005 s by 3e-5
  use_error_control: true            # our choice
