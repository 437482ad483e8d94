# particle_beacon (particle_static's world, the paper's Section V-A, with a radio beacon as the source) with log-normal
# shadowing: a smooth random field S(p), 2 dB standard deviation, Gaussian correlation of 1 m, added to the RSSI.
# The agent's inverted path loss is then f0 = (r2 + d0^2) 10^(-S / (5 n)) - d0^2: no longer zero only at the source.
# Every value carries its origin: "paper" (Section V-A) or "our choice" (the paper does not give it).
name: particle_beacon_shadowed
description: particle_beacon with shadowing, a smooth random field of 2 dB standard deviation and 1 m correlation on the RSSI.
world:
  workspace:
    center: [0.0, 0.0]      # paper: a circled environment centred at the origin (centre implied by the figure)
    radius: 3.0             # paper: radius 3 m
  obstacles:                # paper: five round obstacles of radius 0.25 m, all known to the agent
    - {center: [-1.0, 0.0], radius: 0.25, known: true}
    - {center: [-0.2, 1.2], radius: 0.25, known: true}
    - {center: [1.0, 0.7], radius: 0.25, known: true}
    - {center: [1.0, -1.0], radius: 0.25, known: true}
    - {center: [-0.5, -1.0], radius: 0.25, known: true}
source:
  position: [0.0, 0.0]      # paper: source at (0, 0)
  waypoints: []             # paper: static source
  speed: 0.0                # paper: static source
  start_time: 0.0           # our choice (unused for a static source)
  field: !LogDistance      # our choice: a 2.4 GHz beacon's log-distance path loss, smoothed at the source
    p0_dbm: -40.0           # our choice: RSSI at the source (and at d0 from it, before the smoothing)
    exponent: 2.0           # our choice: free-space path-loss exponent
    d0: 1.0                 # our choice: reference distance [m], the smoothing length
    shadowing_db: 2.0       # our choice: shadowing standard deviation [dB] (indoor measurements report 2 to 8)
    correlation_m: 1.0      # our choice: shadowing correlation length [m]
    seed: 0                 # our choice: the shadowing's draw
esc:
  omega: 40.0               # paper: omega = 40 rad/s
  alpha: 0.07               # paper: alpha = 0.07
  C: -10.0                  # paper: C_x = C_y = -10 (C < 0 descends)
  h: 20.0                   # paper: h = 20 rad/s
navigation:
  k: 6.0                    # paper: k = 6
start: [0.0, 2.5]           # paper: starting point (0, 2.5); the ESC centre p_hat(0)
duration: 150.0             # our choice: long enough to settle
goal_tolerance: 0.05        # our choice: "reached" means |p_hat - p*| <= 5 cm at the end
log_period: 0.01            # our choice: 16 samples per dither period (2 pi / 40 s)
simulator:                  # our choice: measured so that the path agrees with a tight scipy solve to < 1 cm
  integration_scheme: runge_kutta5   # our choice: 5th-order explicit RK with error control
  accuracy: 1.0e-07               # our choice
  max_step_size: 0.02             # our choice: 1/8 of a dither period
  use_error_control: true         # our choice
