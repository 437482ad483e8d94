# The angular-velocity seeker of Cochran and Krstic, "Nonholonomic source seeking with tuning of angular
# velocity" (IEEE TAC 2009), on a TurtleBot3 Burger in a quadratic field, no obstacles: v = V constant,
# Omega = a omega cos(omega t) + C xi sin(omega t), xi the washed-out measurement. It does not converge to
# the source but to a ring about it; the averaged model predicts its radius (model.unicycle_seeking).
# "paper" below is Cochran and Krstic's.
name: turtlebot_ring
description: TurtleBot3 under Cochran-Krstic's turn-rate seeker, circling the source of a quadratic field on a ring.
world:
  workspace:
    center: [0.0, 0.0]      # our choice: no walls in the paper; a workspace about the run
    radius: 5.0             # our choice
  obstacles: []             # paper: no obstacles
source:
  q: [1.0, 1.0]             # our choice: f0 = |x - x*|^2, H = 2
  position: [0.0, 0.0]      # our choice
esc:
  omega: 5.0                # our choice: omega tau = 0.25 for the wheels' 0.05 s lag
  alpha: 0.02               # our choice: not read by this loop (its dither is the heading's, esc.loop.amplitude)
  C: -50.0                  # our choice: the ring's radius sqrt(V J0(a) / (|C| a R_eff H / 2)) = 0.28 m
  h: 0.5                    # our choice: the washout well below omega
  loop: !TurnRate           # paper: the forward speed constant, the turn rate tuned
    speed: 0.06             # our choice: V = 0.06 m/s, with the turn's 0.08 |Omega| m/s within 0.22 m/s
    amplitude: 0.2          # our choice: the heading dither 0.2 rad, its turn rate a omega = 1 rad/s
    measure: f0             # our choice: the raw field (no obstacles)
robot: !Unicycle            # our choice: the ROBOTIS TurtleBot3 Burger
  wheel_radius: 0.033       # our choice: the TurtleBot3 Burger spec, 33 mm
  track: 0.160              # our choice: the TurtleBot3 Burger spec, 160 mm between the wheels
  max_speed: 0.22           # our choice: the TurtleBot3 Burger spec, 0.22 m/s
  max_turn_rate: 2.84       # our choice: the TurtleBot3 Burger spec, 2.84 rad/s
  time_constant: 0.05       # our choice: the wheel motors' first-order time constant
  sensor_offset: 0.08       # paper: the sensor ahead of the centre (the lever the seeker needs); ours: 8 cm
  heading_deg: 90.0         # our choice: across the line to the source at t = 0
  footprint: !Circle        # our choice: a disc about the axle
    radius: 0.105           # our choice: the TurtleBot3 navigation configuration's robot_radius 0.105 m
start: [1.5, 0.5]           # our choice: 1.58 m from the source
duration: 200.0             # our choice: measured, on the ring from about 150 s
goal_tolerance: 0.35        # our choice: within the predicted ring (0.28 m) and its wobble
waive_theorem_assumptions: true # our choice: not the particle's theorem's loop
log_period: 0.05            # our choice: 25 samples per dither period
simulator:                  # our choice
  integration_scheme: runge_kutta3   # our choice
  accuracy: 1.0e-04                  # our choice
  max_step_size: 0.005               # our choice: as turtlebot_known_zhang's
  use_error_control: true            # our choice
