# The TurtleBot3 Burger (differential drive, offset-point control) on the worlds of unknown_worlds_mecanum:
# the same generator, seed for seed the same five unknown obstacles, start and source, discovered by
# proximity at 1.5 m, k grown from 0 by the adaptive policy, phi_0's weight at its default (the base states
# the paper's 0.1). The generator starts a unicycle facing the source (random_worlds.py).
name: unknown_worlds_turtlebot
base: turtlebot_unknown  # its gains (C = -100, alpha = 0.1, omega = 1), the 0.105 m footprint about the axle
duration: 1200.0  # our choice: the horizon of the success criterion [s]; the mecanum sweep's 200 s at 0.8 m/s
                  # is 730 s at 0.22 m/s; measured on these 100 worlds: 95 reach within 600 s, 97 within 1200 s
worlds:
  first_seed: 0  # our choice
  count: 100  # our choice
  generator:  # the values of unknown_worlds_mecanum, so that the worlds are the same
    workspace_radius: 7.0  # paper: the robot workspace radius [m]
    obstacles: 5  # paper: five obstacles
    radius_min: 0.35  # paper: the run's smallest obstacle radius [m]
    radius_max: 0.7  # paper: the run's largest obstacle radius [m]
    start_radius: 5.5  # our choice: the start on this circle [m]
    source_half_width: 2.5  # our choice: the source in the central 5 m square [m]
    gap: 1.4  # our choice: the mecanum sweep's (room for the MPO-500); the Burger needs 2 x 0.105 m [m]
    point_clearance: 1.2  # our choice: the mecanum sweep's; the Burger's own keep-out (0.105 m inflation,
                          # its footprint about the axle 0.08 m behind) is smaller and is checked as well [m]
    unknown: true  # our choice: every obstacle unknown, to be discovered
grid:
  k0_weight: [1.0]  # our choice: the default (navigation.k0_weight), not the base's paper value 0.1
  k_policy: [!Adaptive {k_max: 30, k_above_obstacles: true}]  # our choice: the smallest k with no spurious
                          # minimum and k >= n + 1 for n mapped obstacles (k_policy.py), as the mecanum sweep
stop_when_reached: true  # our choice: a run ends once p_hat has stayed at the source for 5 s
workers: 1  # our choice: one local process
