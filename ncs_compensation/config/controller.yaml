# controller_node has no private parameters but the loop channel's below (an unknown ~key is refused). It reads the plant's
# nominal model A, B, the gain K, the feed-forward N, the horizon H and the set-point schedule from
# the scenario under `scenario` (searched upwards from the node's namespace; see
# paper_scenario.yaml). Topics: subscribes `measurement` (Measurement, tcpNoDelay), publishes
# `control` (ControlPacket: U(s..s+H|s) with the measurement's s, plant session and sample stamp)
# `~counters` (measurements accepted / new_session / older / duplicate / malformed (x or u_prev) /
# stale_session / zero_stamp / future_stamp / past_stamp (stamp_check.h), packets published,
# rejected_bad_layout: crafted bytes refused before deserialization) and `~receipts`
# (PacketReceipt per measurement received, with its verdict; docs/results_contract.md).
# Set-point topic (docs/lab_model.md "Set-point from a topic"): subscribes `setpoint`
# (std_msgs/Float64MultiArray, exactly p finite entries; loop.launch remaps it to
# controller/setpoint). A value is used from the next measurement s on, h(t) = value for all
# t >= s, replacing the scenario's schedule (its later steps too) until the next message; before
# the first message the scenario's setpoint.steps apply. Each change is published latched on
# `~setpoint_used` (SetpointChange: from_k, value), which the run logger puts into trajectory.csv.
# ~counters: setpoint_accepted / setpoint_wrong_length / setpoint_non_finite.
# A continuous plant (scenario plant.continuous, actuator_phase > 0) is predicted on the augmented
# state [x; u_prev]: the Measurement's x (n entries) and u_prev (docs/lab_model.md).
# The loop channel (docs/multihost_dds.md; set by loop.launch's arg `transport`):
#   transport: ros | dds (default ros). ros: TCPROS with tcpNoDelay, one machine or a shared
#     master. dds: Cyclone DDS, best-effort UDP between hosts, no shared master needed; the ROS
#     topic is still published locally (rosbag on each host captures the run), and the DDS
#     topic is `ncs` + the resolved ROS topic name. Cyclone reads its XML from CYCLONEDDS_URI
#     (launch_scripts/cyclonedds/unicast.xml: unicast peers, no multicast).
#   dds/domain_id: DDS domain of the channel (integer 0..230, default 0); both ends must agree.
#   dds/history_depth: keep-last depth of the DDS writer and reader (samples, 1..1000, default 16).
#   dds/delivery: how the DDS reader hands a sample to the node (waitset | listener, default
#     waitset): waitset, the reader's own thread waits and takes it; listener, Cyclone's
#     data-available listener in Cyclone's delivering thread (its scheduling: the Cyclone XML,
#     launch_scripts/cyclonedds/unicast.xml). Compared by `ncs bench --dds`.
# transport: ros
# dds: {domain_id: 0, history_depth: 16, delivery: waitset}

# Diagnostics (docs/ros_loop.md): one status on /diagnostics named after the node, every
# diagnostics/period_s and at once on a level change the node detects. Over each window:
#   drop fraction = new drops / new messages received (drops: measurement_<verdict> other than accepted/new_session, rejected_bad_layout, dds_samples_lost, dds_write_failures; messages: every measurement_<verdict>),
#   deadline-miss fraction = new misses / new instants (the controller has no deadline of its own: no miss fraction).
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
