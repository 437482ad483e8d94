# The paper's loop and the non-stalling (normalized) loop on 100 seeded random worlds.
name: random_worlds
base: particle_static  # the paper's particle gains (C = -10, alpha = 0.07, omega = 40, h = 20, k = 6)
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
grid:
  loop: [!Paper {}, !Normalized {}]  # the paper's ESC; the LogBarrier + speed-normalised ESC
workers: 0  # our choice: one local process per core
