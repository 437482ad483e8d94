# particle_beacon (the paper's Section V-A world and gains, a radio beacon as the source) read through a real receiver:
# the RSSI sampled at 100 Hz, rounded to whole dBm and 10 % of its samples lost (the last value held), before the
# agent inverts the path loss (config.sensors). Every value carries its origin: "paper" (Section V-A) or "our choice".
# The dither's circle (2 alpha = 0.14 m across) spans at most 0.6 dB of RSSI (0.42 dB at the start), less than the 1 dB step: the
# rounded reading stays on one level for most of a circle and the agent stalls, collision-free (docs: Sensor models).
name: particle_beacon_quantized
description: particle_beacon with the RSSI sampled at 100 Hz, rounded to whole dBm and 10 % of the samples lost; stalls on a 1 dB level, collision-free.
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
    shadowing_db: 0.0       # our choice: no shadowing
  sensor:                   # our choice: applied in order to the measured RSSI before the agent's transform
    - !SampleHold {period: 0.01}                 # our choice: a 100 Hz receiver (16 samples a dither period)
    - !Quantized {step: 1.0}                     # our choice: RSSI reported in whole dBm
    - !Dropout {probability: 0.1, seed: 0}       # our choice: 10 % of the samples lost, the last one held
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
