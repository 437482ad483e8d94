# unknown_worlds (the same 100 worlds, gains and adaptive k) for every source field with the agent's estimates
# right and no shadowing or noise: the quadratic, a Gaussian, a light (inverse square), a radio beacon (RSSI) and a
# gas plume in a steady wind, turned in each world to blow from the source towards the start (a plume is found
# from inside it; plume_worlds keeps the wind fixed).
name: field_worlds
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
  wind_towards_start: true  # our choice: the plume's start downwind of its source (the other fields have no wind)
grid:
  C: [-10.0]  # paper: the particle run's C (the base's -50 is for its own world)
  loop: [!Normalized {}]  # our choice: the LogBarrier + speed-normalised ESC
  k_policy: [!Adaptive {k_max: 30, k_above_obstacles: true}]  # our choice: as unknown_worlds
  field:  # our choice: each field's defaults (config.fields)
    - !Quadratic {}
    - !Gaussian {sigma: 1.5}
    - !InverseSquare {}
    - !LogDistance {}
    - !Plume {wind: [0.0, 1.0]}  # our choice: 1 m/s (its direction set per world)
stop_when_reached: true  # our choice: a run ends once p_hat has stayed at the source for 5 s
workers: 0  # our choice: one local process per core
