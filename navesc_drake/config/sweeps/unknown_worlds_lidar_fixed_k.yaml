# The paper's particle gains with the non-stalling loop on seeded random worlds whose five obstacles are all
# unknown, mapped by a lidar, with k fixed at 6. The same worlds with k grown from 0 by the adaptive policy:
# unknown_worlds_lidar.
name: unknown_worlds_lidar_fixed_k
base: particle_lidar  # a 180-beam lidar of range 1.5 m at 10 Hz, fitted circles with a 5 cm guard
duration: 200.0  # our choice: the horizon of the success criterion [s]
worlds:
  first_seed: 0  # our choice
  count: 100  # our choice
  generator:
    workspace_radius: 3.0  # our choice: the paper's particle workspace radius [m]
    obstacles: 5  # our choice
    radius_min: 0.15  # our choice [m]
    radius_max: 0.35  # our choice [m]
    start_radius: 2.3  # our choice: the start on this circle [m]
    source_half_width: 1.0  # our choice: the source in the central 2 m square [m]
    gap: 0.1  # our choice: between obstacles, and obstacle to wall [m]
    point_clearance: 0.3  # our choice: obstacle to start and to source [m]
    unknown: true  # our choice: every obstacle unknown, to be discovered
grid:
  C: [-10.0]  # paper: the particle run's C (the base's -50 is for its own world)
  loop: [!Normalized {}]  # our choice: the LogBarrier + speed-normalised ESC
  k: [6.0]  # paper: the particle run's k = 6
  k_policy: [!Fixed {}]  # our choice: k stays 6 at every discovery
stop_when_reached: true  # our choice: a run ends once p_hat has stayed at the source for 5 s
workers: 0  # our choice: one local process per core
