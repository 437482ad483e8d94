# The paper's particle gains with the non-stalling loop on seeded random worlds whose five obstacles are all
# unknown, mapped by a lidar, k grown from 0 by the adaptive policy. The same worlds with a fixed k:
# unknown_worlds_lidar_fixed_k; discovered by proximity: unknown_worlds and unknown_worlds_fixed_k.
name: unknown_worlds_lidar
base: particle_lidar  # a 180-beam lidar of range 1.5 m at 10 Hz, fitted circles with a 5 cm guard, k = 0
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
  k0_weight: [1.0]  # the default (navigation.k0_weight), not the base's paper value 0.1
  C: [-10.0]  # paper: the particle run's C (the base's -50 is for its own world and loop)
  loop: [!Normalized {}]  # our choice: the LogBarrier + speed-normalised ESC
  k_policy: [!Adaptive {k_max: 30, k_above_obstacles: true}]  # our choice: the smallest k with no spurious
                          # minimum and k >= n + 1 for n mapped obstacles (k_policy.py)
stop_when_reached: true  # our choice: a run ends once p_hat has stayed at the source for 5 s
workers: 0  # our choice: one local process per core
