name: quadrotor_unknown
description: The spheres of quadrotor_known unknown to the quadrotor, discovered within 0.8 m, k grown from 0.
world:
  workspace:
    center: [0.0, 0.0, 2.0]   # our choice: the paper's 3 m environment as a ball, 2 m above the floor
    radius: 3.0               # paper: radius 3 m
  obstacles:                  # paper: five round obstacles of radius 0.25 m at its x, y; z our choice
    - !Sphere {center: [-1.0, 0.0, 2.3], radius: 0.25, known: false}     # paper: (-1.0, 0.0); z our choice
    - !Sphere {center: [-0.2, 1.2, 2.4], radius: 0.25, known: false}     # paper: (-0.2, 1.2); z our choice
    - !Sphere {center: [1.0, 0.7, 1.7], radius: 0.25, known: false}      # paper: (1.0, 0.7); z our choice
    - !Sphere {center: [1.0, -1.0, 2.2], radius: 0.25, known: false}     # paper: (1.0, -1.0); z our choice
    - !Sphere {center: [-0.5, -1.0, 1.6], radius: 0.25, known: false}    # paper: (-0.5, -1.0); z our choice
source:
  q: [1.0, 1.0, 1.0]          # paper: q_x = q_y = 1.0; q_z = 1.0 our choice
  position: [0.0, 0.0, 2.0]   # paper: the source at the centre
esc:
  omega: 2.0                  # our choice: a dither the vehicle follows (|G| = 1.2, 6 degrees of lag)
  alpha: 0.2                  # our choice [m]
  C: -5.0                     # our choice: with the speed cap below; -10 leaves the centre 6 cm off
  h: 1.0                      # our choice: omega / 2, as the paper's robot runs
navigation:
  k: 0.0                      # paper (unknown worlds): the agent starts from k = 0
  k_policy: !Increment {}     # paper: k grows by one at each discovery
  inflation: 0.4              # our choice: the arm (0.15 m) and the vehicle's dither (0.2 x 1.2 m)
robot: !Quadrotor {}          # our choice: Drake's QuadrotorPlant, the LQR and the speed cap of its defaults
start: [1.6, 1.6, 2.8]        # our choice
duration: 150.0               # our choice
detection: !Proximity        # our choice: discovery by proximity
  range: 0.8                  # our choice: 0.8 m from the surface (the inflation and half a metre)
goal_tolerance: 0.15          # our choice: within the vehicle's arm length of the source
log_period: 0.02              # our choice: 157 samples per dither period
waive_theorem_assumptions: true  # our choice: epsilon = alpha |C| / omega = 0.5, as the paper's robot runs
simulator:                    # our choice
  integration_scheme: runge_kutta5   # our choice: 5th-order explicit RK with error control
  accuracy: 1.0e-05                  # our choice: the path within 6e-6 m of a 1e-10 run over 60 s (measured)
  max_step_size: 0.02                # our choice
  use_error_control: true            # our choice
