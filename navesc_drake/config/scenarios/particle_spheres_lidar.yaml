# The five spheres of particle_spheres, unknown to the agent and mapped from a simulated 3-D range
# scanner: every beam's hits clustered into obstacles, each fitted by a sphere (algebraic fit, refined to
# the least squares of its geometric distances) once its hits determine it. Every value carries its
# origin: "paper" or "our choice" (the paper does not give it).
name: particle_spheres_lidar
description: The five spheres of particle_spheres unknown, mapped by a 3-D lidar (sphere fits), k grown from 0.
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
  inflation: 0.05             # our choice: a 5 cm guard around every fitted sphere (as particle_lidar)
detection: !Lidar             # our choice: a 3-D range scanner (the paper's future work)
  beams: 2000                 # our choice: the Fibonacci sphere of 2000 directions (neighbours 4 to 6.7 degrees apart, every direction within 3.5 degrees of a beam)
  max_range: 1.5              # our choice (as particle_lidar)
  rate: 10.0                  # our choice: scans per second (as particle_lidar)
  noise_std: 0.0              # our choice: noise-free ranges
  seed: 0                     # our choice
  min_hits: 8                 # our choice: hits on an obstacle before it enters the map (as particle_lidar)
  fit: circle                 # our choice: in space the fit is the sphere (the world's obstacles are spheres)
start: [0.6, 1.9, 1.2]        # our choice (as particle_spheres)
duration: 120.0               # our choice
goal_tolerance: 0.05          # our choice
log_period: 0.01              # our choice
simulator:                    # our choice: as particle_static
  integration_scheme: runge_kutta5   # our choice: 5th-order explicit RK with error control
  accuracy: 1.0e-07                  # our choice
  max_step_size: 0.02                # our choice: 1/8 of a dither period
  use_error_control: true            # our choice
