# field_worlds' gas plume with the wind fixed in the world, 1 m/s along +y, so that the start lies anywhere about
# the plume: up or across the wind it is outside the plume's cone, where f0 grows as exp(2 a (r - s)) and phi is
# close to 1 (field_worlds turns the wind towards each start).
name: plume_worlds
base: particle_unknown_adaptive  # proximity at 0.5 m, the filter reset on, k = 0 and the adaptive policy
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
  wind_towards_start: false  # our choice: the wind fixed, wherever the start lies
grid:
  C: [-10.0]  # paper: the particle run's C (the base's -50 is for its own world)
  loop: [!Normalized {}]  # our choice: the LogBarrier + speed-normalised ESC
  k_policy: [!Adaptive {k_max: 30, k_above_obstacles: true}]  # our choice: as unknown_worlds
  field: [!Plume {wind: [0.0, 1.0]}]  # our choice: field_worlds' plume, its wind fixed along +y
stop_when_reached: true  # our choice: a run ends once p_hat has stayed at the source for 5 s
workers: 0  # our choice: one local process per core
