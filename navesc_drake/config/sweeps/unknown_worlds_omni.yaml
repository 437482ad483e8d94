# The triple-omniwheel robot of the paper's run, with its sampled ESC, on seeded random worlds whose five
# obstacles are all unknown, discovered by proximity at 0.5 m, k grown from 0 by the adaptive policy, phi_0's
# weight at its default (the base states the paper's 0.1).
name: unknown_worlds_omni
base: omni_unknown  # the paper's robot gains (C = -20, alpha = 0.15, omega = 2.5 pi), a 0.2 m disc footprint
duration: 200.0  # our choice: the horizon of the success criterion [s]
worlds:
  first_seed: 0  # our choice
  count: 100  # our choice
  generator:
    workspace_radius: 2.2  # paper: the omni workspace radius [m]
    obstacles: 5  # paper: five obstacles
    radius_min: 0.1  # our choice [m] (the paper's are 0.13 m)
    radius_max: 0.15  # our choice [m]
    start_radius: 1.6  # our choice: the start on this circle [m]
    source_half_width: 0.7  # our choice: the source in the central 1.4 m square [m]
    gap: 0.45  # our choice: room for the robot between inflated obstacles (2 x 0.2 m and 0.05 m) [m]
    point_clearance: 0.5  # our choice: an inflated obstacle (0.2 m) clear of the start and the source [m]
    unknown: true  # our choice: every obstacle unknown, to be discovered
grid:
  k0_weight: [1.0]  # the default (navigation.k0_weight), not the base's paper value 0.1
stop_when_reached: true  # our choice: a run ends once p_hat has stayed at the source for 5 s
workers: 0  # our choice: one local process per core
