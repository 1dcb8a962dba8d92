# Parameters of the delay monitor node (~ private parameters; docs/monitor.md). It watches the
# actuator's applied ages r_k (AppliedControl.age) and estimates the age chain P^r (eq. (6)) on a
# sliding window, tests the window against the configured chain, advises a horizon H, and re-runs
# the mean-square stability test on the live chain. The sampling period T is the scenario's
# (/scenario/sampling_period_s). Every key is optional; unknown keys are refused.

# The chain the loop was designed for: ages and P^r. Default: the scenario's delay.states and
# delay.transition_matrix. Both or neither; P^r must respect r_{k+1} <= r_k + 1.
# states: [1, 2, 3]
# transition_matrix: [[0.4, 0.6, 0.0], [0.2, 0.3, 0.5], [0.2, 0.3, 0.5]]

# Length of the sliding window, seconds, > 0 (rounded to whole samples, >= 2 samples). The
# estimate and the test use the one-step transitions of the last window_s / T samples.
# Default 600 (1200 samples at T = 0.5 s).
window_s: 600.0

# Time between change tests, seconds, > 0 (rounded to whole samples, >= 1). Default 10.
test_period_s: 10.0

# The window must hold at least min_fill * (window samples - 1) transitions before a test runs
# (after start-up or a long gap), in (0, 1). Default 0.5.
min_fill: 0.5

# Target false alarms per hour on the configured chain: alarming tests per hour, > 0 and below the
# tests per hour (3600 / test_period_s). The per-test level is
# alpha = false_alarms_per_hour * test_period_s / 3600. Default 0.1 (one per ten hours).
false_alarms_per_hour: 0.1

# Two-sided level of the intervals of the estimated entries, in (0, 1). Default 0.95.
confidence: 0.95

# Horizon advice: the wanted bound on the held fraction Pr{age > H}, in [0, 1]; the smallest H in
# 1..10 under it is published. Default 0.01.
hold_target: 0.01

# Time between published estimates (topic ~estimate, diagnostics), seconds, in (0, 3600].
# Default 1.
publish_period_s: 1.0

# Time between live mean-square stability tests on the estimated chain (low-priority thread),
# seconds, in (0, 3600]. Default 30.
stability_period_s: 30.0

# The watched loop's actuator mode (the actuator's `mode` parameter), whose loop the live
# mean-square test models: compensated (the paper's loop, the derived Pi(r)) or consistent (the
# consistent actuator's loop, docs/consistent.md). uncompensated is refused: no model of that loop
# exists here. Default compensated.
actuator_mode: compensated

# Diagnostics WARN when the mean-square margin 1 - rho(T) of the live chain is below this, in
# [0, 1); ERROR when the live chain is not mean-square stable (margin <= 0). Default 0.05.
stability_margin_warn: 0.05

# Diagnostics (docs/ros_loop.md): one status on /diagnostics named after the node, every
# diagnostics/period_s and at once when a new estimate is published. The monitor weighs no drop
# or deadline-miss fractions of its own (it is not part of the loop): its level is its verdict,
# ERROR when the live chain makes the loop mean-square unstable, WARN on a detected change or a
# margin under stability_margin_warn, else OK. Its ~counters: samples, no_packet, censored, gaps,
# tests, alarms, plant_sessions, receipts_accepted, receipts_dropped.
#   diagnostics/period_s: update period (s, 0.05..60, default 1.0).
#   diagnostics/drop_warn_fraction, drop_error_fraction, miss_warn_fraction,
#   miss_error_fraction: accepted as for every node (see actuator.yaml); unused here.
diagnostics:
  period_s: 1.0
