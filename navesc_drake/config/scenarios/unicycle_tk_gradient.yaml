# The gradient counterpart of unicycle_tk_newton (the same gains, d = 1).
# Todorovski and Krstic, "Newton nonholonomic source seeking for distance-dependent maps" (IEEE TAC 2025):
# their simulation, the Newton forward-speed seeker on a unicycle in a quadratic map, no obstacles.
# Their F = F* - (H / 2) |x - x*|^2 is maximised; the package minimises: the loop measures the raw field
# f0 = (H / 2) |x - x*|^2 = F* - F with C = -c (F* drops out in the washout). Their c = omega^(1 - p),
# alpha~ = alpha omega^p are the package's C = -omega^(1 - p) and the dither's displacement
# alpha~ / omega = alpha omega^(p - 1). "paper" below is theirs.
name: unicycle_tk_gradient
description: "Todorovski-Krstic's comparison, the gradient forward-speed seeker (Zhang et al. 2007), H 0.01, from (4, -4)."
world:
  workspace:
    center: [0.0, 0.0]      # our choice: no walls in the paper; a big workspace about the run
    radius: 50.0            # our choice: far beyond the run (the paper has no workspace)
  obstacles: []             # paper: no obstacles
source:
  q: [0.005, 0.005]         # paper: H = 0.01, f0 = (H / 2) |x - x*|^2
  position: [1.0, -1.0]     # paper: x* = (1, -1)
esc:
  omega: 15.0               # paper: omega = 15 rad/s
  alpha: 0.693467           # paper: alpha = 2, p = 0.61: alpha~ / omega = 2 * 15^(0.61 - 1) m (alpha~ = 10.40 m/s)
  C: -2.876421              # paper: c = omega^(1 - p) = 15^0.39 (negative: the package descends f0 = F* - F)
  h: 0.5                    # our choice: the washout's cut-off nu' = h (J - nu), far below omega
  loop: !ForwardSpeed       # paper: the gradient seeker they compare with (Zhang et al. 2007)
    omega0: 1.0             # paper: omega0 = 1 rad/s
    measure: f0             # our choice: the raw field (no obstacles: phi would be a transform of it)
robot: !Unicycle            # paper: a kinematic unicycle; its speeds (10.6 m/s) are no TurtleBot's
  max_speed: 1000.0         # our choice: no limit the run meets (the paper's unicycle has none)
  max_turn_rate: 1000.0     # our choice: no limit the run meets
  time_constant: 0.001      # our choice: wheels 15 times faster than the dither's period / (2 pi) (the paper's have no lag)
  sensor_offset: 0.0        # paper: the sensor on the unicycle's centre
  heading_deg: 0.0          # our choice: the paper does not give theta(0)
  footprint: !Circle        # our choice: a disc about the axle
    radius: 0.105           # our choice: a TurtleBot3's, for the goal tolerance only
start: [4.0, -4.0]          # paper: x(0) = (4, -4)
duration: 60.0              # paper: the distances at 20 s and 60 s
goal_tolerance: 0.105       # our choice: the dither centre within the footprint's radius of x*
waive_theorem_assumptions: true # our choice: the paper's own gains, not the particle's theorem's
log_period: 0.01            # our choice: 42 samples per dither period
simulator:                  # our choice
  integration_scheme: runge_kutta3   # our choice
  accuracy: 1.0e-04                  # our choice
  max_step_size: 0.002               # our choice: within RK3's stability for the wheels' 1 ms lag
  use_error_control: true            # our choice
