# The particle in space on seeded random worlds of six spheres, all unknown, discovered by proximity at
# 0.5 m, k grown from 0 by the paper's +1 rule (the base particle_spheres_unknown). The same worlds known
# to the agent from the start: space_worlds_known.
name: space_worlds
base: particle_spheres_unknown  # the paper's particle gains in space, proximity at 0.5 m, k = 0 and +1
duration: 400.0  # our choice: the horizon of the success criterion [s]: with k from 0 and the paper's C the
                # centre is slower in space (measured: 90 of 100 worlds reached by 200 s, 99 by 400 s)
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
    unknown: true  # our choice: every obstacle unknown, to be discovered
stop_when_reached: true  # our choice: a run ends once p_hat has stayed at the source for 5 s
workers: 0  # our choice: one local process per core
