name: particle_spheres
description: The paper's particle run lifted into space - five known spheres, static source at the origin.
world:
  workspace:
    center: [0.0, 0.0, 0.0]   # paper: the environment centred at the origin, lifted to a ball (our choice)
    radius: 3.0               # paper: radius 3 m
  obstacles:                  # paper: five round obstacles of radius 0.25 m; their heights are our choice
    - !Sphere {center: [-1.0, 0.0, 0.3], radius: 0.25}     # paper: (-1.0, 0.0); z our choice
    - !Sphere {center: [-0.2, 1.2, 0.4], radius: 0.25}     # paper: (-0.2, 1.2); z our choice
    - !Sphere {center: [1.0, 0.7, -0.3], radius: 0.25}     # paper: (1.0, 0.7); z our choice
    - !Sphere {center: [1.0, -1.0, 0.2], radius: 0.25}     # paper: (1.0, -1.0); z our choice
    - !Sphere {center: [-0.5, -1.0, -0.4], radius: 0.25}   # paper: (-0.5, -1.0); z our choice
source:
  q: [1.0, 1.0, 1.0]          # paper: q_x = q_y = 1.0; q_z = 1.0 our choice (the same in every axis)
  position: [0.0, 0.0, 0.0]   # paper: source at the origin
esc:
  omega: 40.0                 # paper: omega = 40 rad/s (the third axis at 1.5 omega: our choice, model.dither)
  alpha: 0.07                 # paper: alpha = 0.07
  C: -10.0                    # paper: C = -10
  h: 20.0                     # paper: h = 20 rad/s
navigation:
  k: 6.0                      # paper: k = 6
start: [0.6, 1.9, 1.2]        # our choice: the paper's start (0, 2.5) moved off the plane, inside the ball
duration: 120.0               # our choice: long enough to settle
goal_tolerance: 0.05          # our choice: "reached" means |p_hat - p*| <= 5 cm at the end
log_period: 0.01              # our choice: 16 samples per dither period (2 pi / 40 s)
simulator:                    # our choice: as particle_static but for the accuracy
  integration_scheme: runge_kutta5   # our choice: 5th-order explicit RK with error control
  accuracy: 1.0e-06                  # our choice: the path within 5.8e-5 m of a 1e-10 run over the whole run (measured;
                                     # the planar scenarios' 1e-7: 6.9e-6 m, at 1.9 times the wall time)
  max_step_size: 0.02                # our choice: 1/8 of a dither period
  use_error_control: true            # our choice
