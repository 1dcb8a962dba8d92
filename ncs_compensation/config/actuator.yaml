# actuator_node private parameters (~). The loop timing (T, θ = actuator_phase, H, q) comes from
# the scenario under `scenario` (searched upwards from the node's namespace, see
# paper_scenario.yaml). Topics: subscribes `control` (ControlPacket) and `measurement` (the local
# plant's samples: grid and plant session), publishes `applied` (AppliedControl, one per instant)
# `~counters` (Counters, 1 Hz and at shutdown: accepted, dropped_<reason> of the control packets,
# measurement_rejected_<reason> of the local samples, rejected_bad_layout, unknown_inputs, ...)
# and `~receipts` (PacketReceipt per control packet received, with its verdict). Unknown keys are
# refused.

# compensated: apply U(k|s) from the buffer, hold the last value when the age exceeds H
# (paper eq. 9, Sec. 3.3). uncompensated: apply U(s|s) whatever the age (eq. 5).
# consistent (beyond the paper, docs/consistent.md): apply U(k|s) − K Σ_{j<r} A^{r−1−j} B
# (u(s+j) − U(s+j|s)), i.e. N h(k) − K X̃(k|s) with X̃ integrated from X(s) with the inputs this
# actuator really applied at s..k−1; A, B, K are the scenario's nominal model (the controller's),
# the packet is unchanged; hold the last value when the age exceeds H, as compensated. Equal to
# compensated bit for bit while the applied inputs are the packet's own. An input not in its
# history (the first packets after a start or a plant restart) is taken as U(t|s) and counted as
# `unknown_inputs` in ~counters (reported in the diagnostics). The history holds the value chosen
# before the u_min/u_max clip and the safe command below.
# Default compensated.
mode: compensated

# Stop ticking when no plant sample arrived for this many periods (>= 1, default 5): the plant
# stopped; ticking resumes, re-anchored, when a plant (session) publishes again. Also the
# local_feedback fallback's bound (below): it holds the last value for at most this many
# instants (rounded up) without the plant's measurement of the instant, then outputs the safe
# command.
plant_silence_periods: 5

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

# What the actuator outputs to a plant that is not ours (lab_loop.launch, docs/lab.md):
#   none (default): only `applied` (AppliedControl), for plant_node, the simulated plant.
#   float64_multi_array: also `command` (std_msgs/Float64MultiArray, data = the q values, the
#     ros_control JointGroup*Controller convention), published at each tick. The value acts from
#     the instant it is output, so the scenario must have actuator_phase 0 (U(k|s) output at t_k,
#     from the packets that arrived before t_k: ages >= 1, the zero-order-hold model exact);
#     θ > 0 adds θT of input delay: accepted only when the model contains it (a `plant.continuous`
#     scenario, whose model at θ > 0 is the augmented [x; u(k-1)] one), refused otherwise.
output_type: none

# true: the co-located delay-free reference. Each accepted packet's U(s|s) is output on arrival
# (its computation + transport time since t_s is its only delay, counted as arrival_delay_mean_us
# and arrival_delay_max_us in ~counters); the tick at t_k only watches hold_timeout_s. Use with a
# passthrough control channel. Default false.
apply_on_arrival: false

# Input limits, one entry per input (q entries each, u_min < u_max; default unlimited): the output
# is clipped, counted (~counters clipped) and flagged (AppliedControl.clipped).
# u_min: [-10.0]
# u_max: [10.0]

# Safe state: when no packet with age <= H has been applied for this long (seconds, [0, 3600);
# 0 = default: hold the last value without limit, the paper's Sec. 3.3), the actuator outputs
# its fallback (below; default safe_command), flags it, counts it and leaves it on the next fresh
# packet. Also in mode uncompensated, whose buffer applies U(s|s) at any age: a packet older than
# H is not fresh. The safe command is flagged in AppliedControl.safe_state and counted
# (safe_state_entries: runs of safe commands, safe_state_instants). With output_type
# float64_multi_array it is also output once when the plant's samples stop (plant_silence_periods;
# counted as safe_state_plant_silent), since no tick follows then, whatever the fallback.
hold_timeout_s: 0

# The safe command, q entries within [u_min, u_max]; default the scenario's operating_point.u
# (u_op, zeros when the scenario has none), the input that holds the plant at its operating point.
# safe_command: [0.0]

# What replaces the buffer's value after hold_timeout_s without a fresh packet (age <= H), until
# the next fresh packet (docs/lab.md "When things fail"): safe_command | hold_last |
# local_feedback, default safe_command (the safe state above). Each is flagged in
# AppliedControl.fallback (1 safe_command, 2 hold_last, 3 local_feedback; 0 while the buffer's
# value is output), counted in ~counters (fallback_entries: episodes, fallback_instants) and
# makes the diagnostics ERROR from the tick that enters it to the first fresh packet.
#   safe_command: the constant safe_command (AppliedControl.safe_state; right for a plant that is
#     stable with it, wrong for an inverted pendulum or an arm under gravity).
#   hold_last: the value output last, kept (safe_command when nothing was output yet).
#   local_feedback: u = -K_fb X(k), clipped to [u_min, u_max], at each tick, from the local
#     plant's measurement of the same instant k (the `measurement` topic, on the plant host: no
#     network). K_fb is the scenario's controller.fallback_K (default controller.K, so the
#     actuator and check_stability read the same gain; X = [x; u(k-1)] on an augmented model).
#     The tick waits for that measurement up to a quarter of the rest of the period, (1 - θ)T/4
#     of ROS time (composed: the sensor's thread hands it over in the process, no wait). Without
#     it in time the instant holds the last value (counted: fallback_states_missing); after
#     plant_silence_periods such instants in a row the safe command, until a measurement of its
#     instant arrives in time again.
# hold_last and local_feedback need hold_timeout_s > 0 (refused at start otherwise: the fallback
# could never engage).
fallback: safe_command

# The command topic watched (output_type float64_multi_array): when `command` has had no
# subscriber for this long after it had one (the plant's driver went away), the diagnostics are
# ERROR and ~counters command_subscriber_lost counts it; OK again at the next subscriber. Seconds,
# (0, 3600), default 1.0; looked at every 0.1 s.
command_subscriber_timeout_s: 1.0

# What the actuator outputs on `command` when it stops (SIGINT/SIGTERM, rosnode kill, nodelet
# unload or the loop_manager's shutdown): safe_command (default: safe_command once, the last
# message on the topic; the node gives roscpp 0.1 s to write it) | none (nothing: the plant keeps
# the last command).
command_on_shutdown: safe_command

# Diagnostics (docs/ros_loop.md): one status on /diagnostics named after the node, every
# diagnostics/period_s and at once on a level change the node detects. Over each window:
#   drop fraction = new drops / new messages received (drops: dropped_<reason>, measurement_rejected_<reason>, rejected_bad_layout, dds_samples_lost; messages: accepted + dropped_<reason>),
#   deadline-miss fraction = new misses / new instants (misses: ticks_late; instants: applied + ticks_late).
#   diagnostics/period_s: update period (s, 0.05..60, default 1.0).
#   diagnostics/drop_warn_fraction: WARN above this drop fraction (0..1, default 0.1).
#   diagnostics/drop_error_fraction: ERROR above it (drop_warn_fraction..1, default 0.5).
#   diagnostics/miss_warn_fraction: WARN above this deadline-miss fraction (0..1, default 0.0:
#     any miss).
#   diagnostics/miss_error_fraction: ERROR above it (miss_warn_fraction..1, default 0.1).
#   diagnostics/hold_error_s: ERROR while the actuator has been holding (no packet of age <= H
#     applied) for longer than this (s, > 0, default 0.2 = 10 T at T = 20 ms); OK again at the
#     first instant that applies a packet. The status also gives the hold state, the held
#     stretch (since k, for s) and the ages r_k of the window's applied instants (min/mean/max).
#     Independently of it, the status is ERROR while a fallback is output (hold_timeout_s and
#     fallback above), from the tick that enters it to the first fresh packet, and while the
#     command topic has no subscriber (command_subscriber_timeout_s).
#   diagnostics/hold_warn_fraction: WARN when more than this fraction of the window's instants
#     were held (0..1, default 0.2).
diagnostics:
  period_s: 1.0
  drop_warn_fraction: 0.1
  drop_error_fraction: 0.5
  miss_warn_fraction: 0.0
  miss_error_fraction: 0.1
  hold_error_s: 0.2
  hold_warn_fraction: 0.2
