# The paper's simulation scenario (§5), and the manual of every scenario key.
# Load with: simulate_scenario --scenario paper_scenario.yaml, or ./launch_scripts/ncs run.
# Every key is required unless a default is given. Unknown keys are rejected (a typo is an error).
# Matrices are lists of rows: [[a11, a12], [a21, a22]]. Sizes: n states, q inputs, p outputs.

# Free text, written into summary.md.
name: "paper scenario (Sec. 5): square wave, F(k) = sin(k), P^r over ages {1,2,3}"

# The scenario's own file (a path, optional): a relative `{file: ...}` of controller.K or
# fallback_K resolves against its folder. Not needed in a file read directly (its own folder is
# used); the launch files set it, `<param name="scenario/source_file" value="$(arg scenario)"/>`,
# when they load the scenario onto the parameter server, where the file's path is lost. Without
# it, a relative gain file read from the parameter server is refused.
# source_file: /path/to/this_scenario.yaml

# Sampling period T in seconds, > 0. The results of a discrete plant do not depend on it; the ROS
# loop runs at this period unless --sampling-period overrides it. A continuous plant
# (plant.continuous) is discretized for the period actually used, the override included.
sampling_period_s: 0.5

# Actuator phase θ, in (0, 1), default 0.5: the actuator applies U(k) at t_k + θT, the plant
# steps at t_k+1. Used by the ROS loop (actuator, delay proxy's age model); no effect offline
# for a discrete plant. A continuous plant is discretized with it (offline too): see plant.
actuator_phase: 0.5

# Logged samples N, integer > 0: rows and metrics cover k = 0..N-1.
steps: 200

# Warm-up samples W before k = 0 with the plant at rest (at operating_point) and h = C x_op (0
# without an operating point), integer >= horizon + 1.
# Default horizon + 1. They fill the actuator buffer (the paper's "initially at a steady state").
warmup_steps: 4

# Seed of the age sequence r_k (integer >= 0). All three variants of one run share it.
seed: 1

# Plant, eq. (1) and (3): X(k+1) = (A + D F(k) E1) X(k) + (B + D F(k) E2) U(k), Y = C X.
# Either the discrete pair A, B (as here), or `continuous: {A: <n x n>, B: <n x q>}` for
# dx/dt = A x + B u instead of A and B (giving both is refused). A continuous pair is discretized
# exactly for the T the run uses (sampling_period_s, after any override) and actuator_phase θ:
# zero-order hold for θ = 0; for θ > 0 the input switches from U(k-1) to U(k) at t_k + θT and the
# model state becomes X = [x; U(k-1)] (n + q entries): A = [[Phi, Gamma1], [0, 0]],
# B = [[Gamma0], [I]], C = [C 0]; the uncertainty acts on x: D = [D; 0], E1 = [E1 0], E2 = E2.
# C, D, E1, E2 are always given on the physical state x. docs/lab_model.md has the details.
plant:
  A: [[1.0013, 0.05], [0.05, 1.0013]]   # n x n nominal state matrix (the controller's model)
  B: [[0.0013], [0.05]]                 # n x q nominal input matrix
  # continuous: {A: [[0.0, 1.0], [0.0, 0.0]], B: [[0.0], [1.0]]}   # instead of A, B
  C: [[0.5, 0.2]]                       # p x n output matrix
  D: [[0.1, 0.0], [0.0, 0.1]]           # n x s1 uncertainty structure, eq. (3)
  E1: [[0.02, 0.17], [0.15, 0.12]]      # s2 x n uncertainty structure, eq. (3)
  E2: [[0.1], [0.09]]                   # s2 x q uncertainty structure, eq. (3)

# F(k) of eq. (3), always with F'F <= I (eq. 4).
uncertainty:
  # zero: F = 0 (nominal plant) | sin: F = sin(k) I, k from 0 at run start (the paper's) |
  # constant: F = `constant` (s1 x s2, spectral norm <= 1) | random: seeded draw per k,
  # entries uniform in [-1, 1] scaled to norm <= 1.
  kind: sin
  # constant: [[0.5, 0.0], [0.0, 0.5]]   # only for kind: constant
  seed: 7                                # only for kind: random; integer >= 0, default 1

controller:
  # q x n state feedback, U = N h - K X, designed without the network. With plant.continuous
  # and actuator_phase > 0 also q x (n+q) on [x; U(k-1)]; a q x n gain is used as [K 0].
  # K: {file: gain.yaml} reads the top-level K of that file (design_gain's output); a relative
  # path is relative to the scenario file's folder (see source_file).
  K: [[10.3, 3.38]]
  # K_fb of the actuator's local_feedback fallback (config/actuator.yaml `fallback`): after
  # hold_timeout_s without a fresh packet the actuator outputs u = -K_fb X(k) from the plant's own
  # measurement of instant k, on the plant host, without the network. q x n like K, on the same
  # state (with plant.continuous and actuator_phase > 0 also q x (n+q) on [x; U(k-1)]; a q x n
  # gain is used as [K_fb 0]); no set-point term: it regulates to the operating point the model
  # was linearized at, u = u_op - K_fb (X - X_op) (operating_point below; X = 0 by default). {file: gain.yaml} reads the top-level K of that file, as for K.
  # check_stability prints the spectral radius of the fallback loop A - B K_fb (no network).
  # Default: controller.K.
  # fallback_K: [[10.3, 3.38]]
  # Set-point feed-forward N (q x p): "auto" (default) = unit DC gain from h to y of the nominal
  # closed loop, N = (C (I - A + BK)^-1 B)^+; or a matrix. The paper's plain h(k) is N = [[1]],
  # which settles y at 0.054 for h = 1.
  feedforward: auto
  # m: the largest age (in samples) under normal network conditions, integer >= 0.
  m: 3
  # H: the packet carries U(s..s+H|s), integer >= m, default m. Ages > H mean network collapse:
  # the actuator holds its last value (paper Sec. 3.3).
  horizon: 3

# The age chain r_k of eq. (6): the age of the packet applied at k, in samples.
delay:
  # State values (ages), distinct integers in 0..m, in the order of the matrix rows.
  states: [1, 2, 3]
  # Row-stochastic P^r: entries in [0, 1], rows sum to 1 (within 1e-9). An age can grow by at
  # most one per step, so P(i -> j) must be 0 for j > i + 1 (the paper's row 1 cannot reach 3).
  transition_matrix:
    - [0.4, 0.6, 0.0]
    - [0.2, 0.3, 0.5]
    - [0.2, 0.3, 0.5]
  # Age at k = -W, one of `states`. Default: drawn from the stationary distribution.
  # initial_state: 1

# Set-point h(k), piecewise constant, known ahead, absolute in output units; before the first
# step and during warm-up the output at the operating point, C x_op (0 by default).
# The default: a value on controller_node's `setpoint` topic replaces it at run time from the
# next measurement on (config/controller.yaml, docs/lab_model.md).
setpoint:
  # k: first sample index with the new value (>= 0, strictly increasing); value: one per output.
  steps:
    - {k: 0, value: [1.0]}
    - {k: 100, value: [0.0]}

# State impulses (beyond the paper; default: none, the key absent or []), applied by the offline
# simulator and by ncs_plant's plant_node alike (so replay_check replays them).
# Each {k, x} adds x to the plant state X(k) at sample k, before the sensor measures it, in every
# variant alike: it shows what a disturbance does to each loop (docs/consistent.md). k: sample
# index, 0 <= k <= steps - 1; x: one entry per state of the plant (the physical state x when
# the plant is given as plant.continuous; the model state's U(k-1) part is left alone), the
# state's units, finite. Several entries add up. sensor_node (a real plant) refuses them.
# disturbances:
#   - {k: 50, x: [0.5, 0.0]}

# State estimator on the plant host (beyond the paper, which measures the whole state; default:
# none, the key absent). For plants that measure only some entries (encoders, a camera) and with
# noise: a steady-state Kalman filter runs where the sensor is, with the inputs the actuator really
# applied, and Measurement.x carries its estimate x^(k|k); controller, actuator and logger are
# unchanged. sensor_node then reads ~state / ~indices as the p measured entries, in C's row order
# (config/sensor.yaml). The gain comes from the discrete Riccati equation of the discretized model
# for the T the run uses (plant.continuous with actuator_phase > 0: on the augmented model, whose
# U(k-1) is known, so only x is estimated). Refused at load: (A, C) not detectable (rank of
# [lambda I - A; C] < n at an eigenvalue |lambda| >= 1), wrong sizes, a standard deviation that
# is not finite and > 0, a covariance that is not symmetric positive definite, and a noise given
# both as std and as covariance. check_stability prints rho((I - L C) A), the estimate error's
# decay per sample (docs/stability.md "With an estimator").
#   C: p x n, p >= 1: row i says what measured entry i is, on the physical state x (the
#      deviation from the operating point the model was linearized at); finite.
#   measurement_std: p standard deviations of the measurement noise v(k), the measured units,
#      each finite and > 0. Or measurement_covariance: p x p, symmetric positive definite.
#      One of the two is required.
#   process_std: n standard deviations of the process noise w(k) per sample, the state's units,
#      each finite and > 0 (how far the model may be off in one sample). Or process_covariance:
#      n x n, symmetric positive definite. One of the two is required.
# estimator:
#   C: [[1.0, 0.0]]
#   measurement_std: [0.01]
#   process_std: [0.001, 0.01]
# Operating point (default: zeros, the key absent), the equilibrium the model (A, B, C, K, N) is
# linearized at, in physical units: x: [n entries] on the physical state x (also for
# plant.continuous; the model's U(k-1) part is u), u: [q entries], each finite, each optional
# (default zeros). The plant's topics, Measurement, AppliedControl, the command, u_min/u_max,
# set-points and the results stay physical; the prediction works on the deviations:
# U = u_op + N (h - C x_op) - K (X - x_op). The plant starts at rest at x_op (the offline
# simulator and ncs_plant's plant_node), the actuator outputs u_op until its first fresh packet
# (bumpless start) and its safe_command defaults to u_op. docs/lab.md "Operating point".
# operating_point: {x: [0.0, 0.0], u: [0.0]}
