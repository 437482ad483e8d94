# The worlds of space_worlds, every sphere known to the agent from the start (k = 6, the paper's).
name: space_worlds_known
base: particle_spheres  # the paper's particle gains in space, k = 6, every obstacle known
duration: 200.0  # our choice: the horizon of the success criterion [s]
worlds:
  first_seed: 0  # our choice
  count: 100  # our choice
  generator:
    workspace_radius: 3.0  # our choice: the paper's particle workspace radius [m], a ball
    obstacles: 6  # our choice
    radius_min: 0.15  # our choice [m]
    radius_max: 0.35  # our choice [m]
    start_radius: 2.3  # our choice: the start on this sphere [m]
    source_half_width: 1.0  # our choice: the source in the central 2 m cube [m]
    gap: 0.1  # our choice: between obstacles, and obstacle to wall [m]
    point_clearance: 0.3  # our choice: obstacle to start and to source [m]
    unknown: false  # our choice: every obstacle known from the start
stop_when_reached: true  # our choice: a run ends once p_hat has stayed at the source for 5 s
workers: 0  # our choice: one local process per core
