# plant_node private parameters (~). The plant itself (A, B, C, D, E1, E2, F(k)), T, the warm-up
# W and the run length N come from the scenario under `scenario` (searched upwards from the node's
# namespace; see ncs_compensation/config/paper_scenario.yaml). Topics: publishes `measurement`
# (Measurement at t_k), subscribes `applied` (AppliedControl), publishes `~counters` (samples,
# deadline misses, applied values received / stale / duplicate / malformed / future, and
# rejected_bad_layout: crafted bytes refused before deserialization).

# Seconds to wait, once the local connections are up, before the first sample k = -W (>= 0,
# default 1.0): lets the rest of the loop (proxies, controller) connect.
start_delay_s: 1.0

# Seconds to wait for the subscribers below before starting anyway with a warning (> 0,
# default 30).
connection_timeout_s: 30.0

# Number of subscribers of `measurement` to wait for (>= 0, default 2: the controller or its
# proxy, and the local actuator; subscribers in one process count once; loop.launch adds the run
# logger when `logged:=true`). The plant also waits for a publisher of `applied`.
expected_subscribers: 2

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
#   drop fraction = new drops / new messages received (drops: applied_stale, applied_duplicate, applied_malformed, applied_future, rejected_bad_layout, dds_write_failures; messages: applied_received),
#   deadline-miss fraction = new misses / new instants (misses: deadline_misses + rejected_inputs; instants: samples).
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
