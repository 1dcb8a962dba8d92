# sensor_node private parameters (~): the paper's sensor timestamping (Sec. 3.1) for a plant that
# is not ours (docs/lab.md "Your own plant"). T, the warm-up W, the run length N and the sizes
# n, q come from the scenario under `scenario` (searched upwards from the node's namespace; see
# paper_scenario.yaml). Topics: subscribes `state` (the plant's state, see input_type) and
# `applied` (AppliedControl of the local actuator: u_prev), publishes `measurement` (Measurement
# at t_k = t_0 + kT on ROS time, k = -W..N: to the controller channel and the local actuator) and
# `~counters` (Counters, 1 Hz and at shutdown: inputs, input_dropped_<reason> with reasons
# unknown_joint | wrong_count | non_finite, samples, stale_input, applied_received,
# applied_<reason> with stale | duplicate | malformed | future, prev_input_missing,
# applied_other_session, rejected_bad_layout, dds_write_failures). Unknown keys are refused.
# With the scenario's `estimator:` block (paper_scenario.yaml; docs/lab.md "Only positions
# measured") the input holds the p measured entries (state / indices list them in the order of
# estimator.C's rows) and each sample runs the steady-state Kalman filter on this host: a
# prediction with u_prev (the input the actuator applied for k - 1), an update with the p entries;
# Measurement.x carries the estimate x^(k|k), n entries. A stale input gives no measurement for k
# and the filter only predicts. Also published then: `~innovation` (std_msgs/Float64MultiArray,
# one per measured sample: the p innovations y(k) - C x^(k|k-1), measured units, then the NIS
# = nu' S^-1 nu, dimensionless, chi-square with p degrees of freedom for a right model).

# Type of `state`: joint_state (sensor_msgs/JointState) or float64_multi_array
# (std_msgs/Float64MultiArray). Default joint_state. A `state` topic advertised with another type
# is refused at start (exit code 3) naming this parameter, the topic and its type.
input_type: joint_state

# joint_state only (required): the n entries of X in the model's order, each `joint/field` with
# field position | velocity | effort, e.g. [slider/position, hinge/position, slider/velocity,
# hinge/velocity]. Exactly n entries (with the scenario's estimator: exactly p, the measured
# entries in estimator.C's row order, e.g. [slider/position, hinge/position]; a message whose
# velocity array is empty is then fine when no velocity is listed). A message without one of the joints, or whose field array
# does not have one entry per name, is dropped and counted (unknown_joint, wrong_count).
state: [slider/position, hinge/position, slider/velocity, hinge/velocity]

# float64_multi_array only (required there, refused with joint_state): the n indices into `data`,
# model order (with the scenario's estimator: the p measured entries), each 0..65535. A message
# too short for them is dropped (wrong_count).
# indices: [0, 1, 2, 3]

# An input older than this at t_k (seconds since it was received, on this node's ROS clock;
# > 0 and < 3600, default 0.02) is refused: no measurement for k (never a made-up state), counted
# as stale_input, warned once per episode of consecutive refusals. Set it to a few of the plant's
# publishing periods.
max_input_age_s: 0.02

# Seconds to wait, once the connections are up, before the first sample k = -W ([0, 3600),
# default 1.0), as plant_node.
start_delay_s: 1.0

# Seconds to wait for the subscribers below and a publisher of `state` before starting anyway
# with a warning ((0, 3600), default 30).
connection_timeout_s: 30.0

# Subscribers of `measurement` to wait for (0..100, default 2: the controller's proxy and the
# local actuator).
expected_subscribers: 2

# Only with the scenario's estimator block (refused without it): samples of the mean NIS that the
# diagnostics test, integer in [1, 10000000], default 100. The status is WARN while the mean over
# the last nis_window updates lies outside its 99 % chi-square band [chi2_{pN}^-1(0.005),
# chi2_{pN}^-1(0.995)] / N (above: the filter is over-confident, the model or the noise levels
# are wrong; below: the noise levels are too large). The band is logged at start.
# nis_window: 100

# The loop channel, as in actuator.yaml: transport ros | dds, dds {domain_id, history_depth,
# delivery}.
# transport: ros

# Diagnostics (docs/ros_loop.md): one status on /diagnostics named after the node, every
# diagnostics/period_s. Over each window:
#   drop fraction = new drops / new messages received (drops: input_dropped_<reason>,
#     applied_<reason>, rejected_bad_layout, dds_write_failures; messages: inputs +
#     applied_received),
#   deadline-miss fraction = new misses / new instants (misses: stale_input, prev_input_missing;
#     instants: samples + stale_input).
#   diagnostics/period_s: update period (s, 0.05..60, default 1.0).
#   diagnostics/drop_warn_fraction: WARN above this drop fraction (0..1, default 0.1).
#   diagnostics/drop_error_fraction: ERROR above it (drop_warn_fraction..1, default 0.5).
#   diagnostics/miss_warn_fraction: WARN above this deadline-miss fraction (0..1, default 0.0:
#     any miss).
#   diagnostics/miss_error_fraction: ERROR above it (miss_warn_fraction..1, default 0.1).
diagnostics:
  period_s: 1.0
  drop_warn_fraction: 0.1
  drop_error_fraction: 0.5
  miss_warn_fraction: 0.0
  miss_error_fraction: 0.1
