# particle_spheres under the Newton-based ESC (Ghaffari, Krstic, Nesic 2012): each axis perturbed at its own
# frequency (omega, 1.5 omega, 2.25 omega: our choice, model.newton), the Hessian and its inverse estimated.
name: particle_spheres_newton
description: The paper's particle run lifted into space - five known spheres, static source at the origin, Newton-based ESC.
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
  omega: 40.0                 # paper: omega = 40 rad/s (the Newton loop's axes at 1, 1.5, 2.25 omega: our choice, model.newton)
  alpha: 0.07                 # paper: alpha = 0.07
  C: -10.0                    # paper: C = -10 (unused by the Newton loop)
  loop: !Newton               # our choice: the Newton-based loop of Ghaffari, Krstic, Nesic (2012): G = M e, H^ = N e, Gamma' = omega_r (Gamma - Gamma H^ Gamma), p_hat' = -K Gamma G
    K: 0.5                    # our choice: the averaged rate e' = -K e [1/s]
    omega_r: 0.2              # our choice: the Riccati filter's rate [rad/s]
    gamma0: 0.5               # our choice: Gamma(0) = gamma0 I
    max_speed: 0.5            # our choice: the cap on |p_hat'| [m/s] (inactive near the source)
    phi_on: 0.02              # our choice: the Riccati filter fully on for y <= phi_on (about 0.2 m from the source)
    phi_off: 0.05             # our choice: off for y >= phi_off (Gamma = gamma0 I, a gradient descent)
  h: 20.0                     # paper: h = 20 rad/s
navigation:
  k: 6.0                      # paper: k = 6
start: [0.6, 1.9, 1.2]        # our choice: the paper's start (0, 2.5) moved off the plane, inside the ball
duration: 120.0               # our choice: long enough to settle
goal_tolerance: 0.05          # our choice: "reached" means |p_hat - p*| <= 5 cm at the end
log_period: 0.01              # our choice: 16 samples per dither period (2 pi / 40 s)
simulator:                    # our choice: as particle_static
  integration_scheme: runge_kutta5   # our choice: 5th-order explicit RK with error control
  accuracy: 1.0e-07                  # our choice
  max_step_size: 0.02                # our choice: 1/8 of a dither period
  use_error_control: true            # our choice
