# unknown_worlds (the same 100 worlds, gains and adaptive k) with a radio beacon whose RSSI carries a log-normal
# shadowing: 0, 2, 4 and 8 dB at correlation lengths 0.5 m and 1 m, each world its own draw (the world's seed).
# The agent inverts the path loss with a margin of 3 standard deviations on p0, so that f0 >= |p - p_s|^2
# wherever the shadowing is below it (config.fields.LogDistance): the safety half of the construction.
name: shadowing_worlds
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
  shadowing_per_world: true  # our choice: each world draws its own shadowing
grid:
  C: [-10.0]  # paper: the particle run's C (the base's -50 is for its own world)
  loop: [!Normalized {}]  # our choice: the LogBarrier + speed-normalised ESC
  k_policy: [!Adaptive {k_max: 30, k_above_obstacles: true}]  # our choice: as unknown_worlds
  field: [!LogDistance {d0: 0.1}]  # our choice: p0 -40 dBm, n = 2; d0 = 0.1 m (at 1 m the path loss's flat top
                          # leaves a plateau of radius d0 sqrt(S ln 10 / (5 n)), 0.68 m at 2 dB)
  shadowing_db: [0.0, 2.0, 4.0, 8.0]  # our choice: none to a cluttered indoor channel
  correlation_m: [0.5, 1.0]  # our choice: two correlation lengths
  margin: [3.0]  # our choice: the agent's margin on p0, in standard deviations of the shadowing
stop_when_reached: true  # our choice: a run ends once p_hat has stayed at the source for 5 s
workers: 0  # our choice: one local process per core
