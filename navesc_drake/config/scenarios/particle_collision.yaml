# A run that must fail safely: the paper's first experiment with the ESC gain C 300 times too large
# (|C| = 3000 >> h = 20 breaks Theorem 1's time-scale separation). The centre p_hat is flung into the
# obstacle at (1.0, 0.7) within 10 ms; the CollisionMonitor ends the run at the contact time with
# collided = true (a result, not an error: `navesc run` exits 0).
name: particle_collision
description: Gains far too large; the run stops at the collision with an obstacle.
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
  alpha: 0.07               # paper: alpha = 0.07
  C: -3000.0                # our choice: 300 times the paper's C = -10, far outside Theorem 1
  h: 20.0                   # paper: h = 20 rad/s
navigation:
  k: 6.0                    # paper: k = 6
start: [1.09, 0.03]         # our choice: 0.42 m below the obstacle at (1.0, 0.7)
duration: 10.0              # our choice: the run ends long before
goal_tolerance: 0.05        # our choice: "reached" means |p_hat - p*| <= 5 cm at the end
waive_theorem_assumptions: true # our choice: the point of this run is a gain far outside Theorem 1
log_period: 0.01            # our choice: 16 samples per dither period (2 pi / 40 s)
simulator:                  # our choice: measured so that the path agrees with a tight scipy solve to < 1 cm
  integration_scheme: runge_kutta5   # our choice: 5th-order explicit RK with error control
  accuracy: 1.0e-07               # our choice
  max_step_size: 0.02             # our choice: 1/8 of a dither period
  use_error_control: true         # our choice
