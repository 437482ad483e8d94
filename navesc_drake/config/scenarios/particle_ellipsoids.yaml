# The particle experiment of the paper's Section V-A lifted into space, with ellipsoid obstacles, all known.
# Every value carries its origin: "paper" or "our choice" (the paper does not give it).
name: particle_ellipsoids
description: The paper's particle run in space - five known turned ellipsoids, static source at the origin.
world:
  workspace:
    center: [0.0, 0.0, 0.0]   # paper: the environment centred at the origin, lifted to a ball (our choice)
    radius: 3.0               # paper: radius 3 m
  obstacles:                  # our choice: ellipsoids at particle_spheres' five centres (the paper's five
                              # obstacle centres, heights our choice), semi-axes [a, b, c] turned by rpy_deg
    - !Ellipsoid {center: [-1.0, 0.0, 0.3], semi_axes: [0.35, 0.18, 0.22], rpy_deg: [0.0, 0.0, 30.0]}
    - !Ellipsoid {center: [-0.2, 1.2, 0.4], semi_axes: [0.40, 0.20, 0.25], rpy_deg: [20.0, 0.0, 75.0]}
    - !Ellipsoid {center: [1.0, 0.7, -0.3], semi_axes: [0.30, 0.18, 0.30], rpy_deg: [0.0, 30.0, 60.0]}
    - !Ellipsoid {center: [1.0, -1.0, 0.2], semi_axes: [0.35, 0.20, 0.20], rpy_deg: [45.0, 0.0, -30.0]}
    - !Ellipsoid {center: [-0.5, -1.0, -0.4], semi_axes: [0.30, 0.15, 0.25], rpy_deg: [0.0, -20.0, 90.0]}
source:
  q: [1.0, 1.0, 1.0]          # paper: q_x = q_y = 1.0; q_z = 1.0 our choice (the same in every axis)
  position: [0.0, 0.0, 0.0]   # paper: source at the origin
esc:
  omega: 40.0                 # paper: omega = 40 rad/s (the third axis at 1.5 omega: our choice, model.dither)
  alpha: 0.07                 # paper: alpha = 0.07
  C: -40.0                    # our choice: as particle_ellipses (with the paper's -10 it is 0.45 m away at 120 s)
  h: 20.0                     # paper: h = 20 rad/s
navigation:
  k: 6.0                      # paper: k = 6
start: [0.0, 2.5, 0.3]        # our choice: the paper's start (0, 2.5), 0.3 m above its plane
duration: 120.0               # our choice: long enough to settle
goal_tolerance: 0.05          # our choice: "reached" means |p_hat - p*| <= 5 cm at the end
log_period: 0.01              # our choice: 16 samples per dither period (2 pi / 40 s)
simulator:                    # our choice: as particle_static
  integration_scheme: runge_kutta5   # our choice: 5th-order explicit RK with error control
  accuracy: 1.0e-07                  # our choice
  max_step_size: 0.02                # our choice: 1/8 of a dither period
  use_error_control: true            # our choice
