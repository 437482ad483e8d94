name: particle_spheres_unknown
description: The five spheres of particle_spheres unknown to the agent, discovered within 0.5 m, k grown from 0.
world:
  workspace:
    center: [0.0, 0.0, 0.0]   # paper: centred at the origin (a ball: our choice)
    radius: 3.0               # paper: radius 3 m
  obstacles:                  # as particle_spheres, unknown at the start (our choice)
    - !Sphere {center: [-1.0, 0.0, 0.3], radius: 0.25, known: false}     # paper: x, y, r; z our choice
    - !Sphere {center: [-0.2, 1.2, 0.4], radius: 0.25, known: false}     # paper: x, y, r; z our choice
    - !Sphere {center: [1.0, 0.7, -0.3], radius: 0.25, known: false}     # paper: x, y, r; z our choice
    - !Sphere {center: [1.0, -1.0, 0.2], radius: 0.25, known: false}     # paper: x, y, r; z our choice
    - !Sphere {center: [-0.5, -1.0, -0.4], radius: 0.25, known: false}   # paper: x, y, r; z our choice
source:
  q: [1.0, 1.0, 1.0]          # paper: q_x = q_y = 1.0; q_z = 1.0 our choice
  position: [0.0, 0.0, 0.0]   # paper: source at the origin
esc:
  omega: 40.0                 # paper: omega = 40 rad/s
  alpha: 0.07                 # paper: alpha = 0.07
  C: -10.0                    # paper: C = -10
  h: 20.0                     # paper: h = 20 rad/s
navigation:
  k: 0.0                      # paper (unknown worlds): the agent starts from k = 0
  k_policy: !Increment {}     # paper: k grows by one at each discovery
  inflation: 0.0              # our choice: a point robot, no guard (as particle_unknown)
detection: !Proximity        # our choice: discovery by proximity
  range: 0.5                  # our choice: a sphere is discovered within 0.5 m of its surface
start: [0.6, 1.9, 1.2]        # our choice (as particle_spheres)
duration: 120.0               # our choice
goal_tolerance: 0.05          # our choice
log_period: 0.01              # our choice
simulator:                    # our choice (as particle_spheres)
  integration_scheme: runge_kutta5   # our choice: 5th-order explicit RK with error control
  accuracy: 1.0e-06                  # our choice: the path within 3.1e-5 m of a 1e-10 run over the whole run (measured;
                                     # the planar scenarios' 1e-7: 6.9e-6 m, at 1.9 times the wall time)
  max_step_size: 0.02                # our choice: 1/8 of a dither period
  use_error_control: true            # our choice
