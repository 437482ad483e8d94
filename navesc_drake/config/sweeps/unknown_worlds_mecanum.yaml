# The MPO-500 (mecanum) of the paper's unknown-world run on seeded random worlds whose five obstacles are all
# unknown, discovered by proximity at 1.5 m, k grown from 0 by the adaptive policy, phi_0's weight at its
# default (the base states the paper's 0.1).
name: unknown_worlds_mecanum
base: mecanum_unknown  # the paper's robot gains (C = -200, alpha = 0.15, omega = 2.5 pi), the real footprint
duration: 200.0  # our choice: the horizon of the success criterion [s]
worlds:
  first_seed: 0  # our choice
  count: 100  # our choice
  generator:
    workspace_radius: 7.0  # paper: the robot workspace radius [m]
    obstacles: 5  # paper: five obstacles
    radius_min: 0.35  # paper: the run's smallest obstacle radius [m]
    radius_max: 0.7  # paper: the run's largest obstacle radius [m]
    start_radius: 5.5  # our choice: the start on this circle [m]
    source_half_width: 2.5  # our choice: the source in the central 5 m square [m]
    gap: 1.4  # our choice: room for the robot between inflated obstacles (2 x 0.594 m and 0.2 m) [m]
    point_clearance: 1.2  # our choice: an inflated obstacle (0.594 m) and the detection range clear of the
                          # start and the source [m]
    unknown: true  # our choice: every obstacle unknown, to be discovered
grid:
  k0_weight: [1.0]  # the default (navigation.k0_weight), not the base's paper value 0.1
  k_policy: [!Adaptive {k_max: 30, k_above_obstacles: true}]  # our choice: the smallest k with no spurious
                          # minimum and k >= n + 1 for n mapped obstacles (k_policy.py)
stop_when_reached: true  # our choice: a run ends once p_hat has stayed at the source for 5 s
workers: 0  # our choice: one local process per core
