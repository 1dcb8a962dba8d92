# The delay proxy (network emulator, docs/delay_proxy.md) of ONE channel, and the manual of every key.
# One proxy sits on the measurement channel (plant -> controller), one on the control channel
# (controller -> actuator); each has its own options. The node reads these keys as ROS parameters
# of its private namespace (rosparam load this file there) and validates them like this file.
# Unknown keys are rejected (a typo is an error), and so are keys of another model than the
# selected one. Times are seconds on the node's steady clock; delays count from arrival at the
# proxy. The proxy never rewrites the sender's stamps or data; it only decides when (and whether,
# and how often) a message is passed on, by its own timer.
#
# This file, as it is, is the paper reproduction on the control channel: the age model makes the
# actuator apply exactly the age sequence r_k that the offline simulator draws for
# paper_scenario.yaml with seed 1. Other models are shown commented out below each key.

# Channel: measurement | control. Required. The age model is for the control channel only.
stream: control

# Seed (integer >= 0), default 1. Every random mechanism draws from its own stream derived from
# it (delay 0, jitter 1, loss 2, reordering 3, duplication 4), one draw per packet whatever
# happens to the packet, so enabling one mechanism never changes the draws of another. The age
# model draws from Rng(seed) itself, exactly as Scenario::sampleAges(seed): use the scenario's seed.
seed: 1

# Sampling period T of the loop, seconds, > 0. Required (markov states and the age model are in
# periods of T; it must be the plant's period).
sampling_period_s: 0.5

# theta in (0, 1): the actuator ticks at t_k + theta*T. Default 0.5. Used by the age model; must
# equal the actuator node's phase.
actuator_phase: 0.5

# Per-packet delay. Optional mapping; default {model: none}. `model` is required in it.
#   none      no delay: released at arrival.
#   constant  delay_s: seconds >= 0, required.
#   iid       independent draw per packet from a table:
#               delays_s: [seconds >= 0, ...] required;
#               probabilities: [in [0, 1], one per delay, sum 1 within 1e-9] required.
#   markov    Markov chain over delay states, one step per packet of this stream:
#               states_periods: [>= 0, ...] delay of each state in sampling periods (may be
#                 fractional), required;
#               transition_matrix: n x n row-stochastic, rows/columns in the order of
#                 states_periods, required;
#               jitter_s: seconds >= 0, default 0: uniform [0, jitter_s) added to every delay;
#               initial_state: one of states_periods, the state of the first packet; default:
#                 drawn from the stationary distribution.
#             delay = states_periods[state] * T + jitter. The ground-truth `state` is the index
#             into states_periods, so realized transitions can be tested against the matrix.
#   age       (control channel only) makes the actuator's applied age r_k (= k - s of its newest
#             packet at tick k) follow a drawn age chain, the paper's P^r (eq. 6):
#               states: [ages, integers >= 0], required;
#               transition_matrix: P^r, required; it must respect the age structure
#                 r_{k+1} <= r_k + 1 (P(i -> j) = 0 for j > i + 1), else the file is refused;
#               initial_state: one of states, the age at k = first_k; default: stationary draw;
#               first_k: integer, the run's first sample index (-warmup_steps), required.
#               switch_at_k: sample index in [first_k, 2^31 - 1]; with
#                 switch_transition_matrix, a scheduled change of network: the ages r_k for
#                 k >= switch_at_k are drawn from
#                 switch_transition_matrix (same states, row of r_{k-1}; it must respect the age
#                 structure too). Both or neither; default: no switch. The ages before the switch
#                 are the unswitched draw. Ground truth: the proxy logs the switch and sets its
#                 parameter ~ground_truth/age_switch_at_k (docs/monitor.md).
#             Semantics (docs/delay_proxy.md "The age model"): the ages r_k are drawn lazily but identically
#             to the offline simulator; with s0 the source of the first control packet, the
#             realized age is r_eff(k) = min(r_k, k - s0). Packet s is released at
#             t_s + (k_s - s)*T + (theta - 0.5)*T, half a period before the tick of k_s, the first
#             k with k - r_eff(k) >= s (t_s = the packet's sample_stamp). If the chain jumps over
#             s (never applied) it is released with the packet that supersedes it (decision
#             superseded). A packet arriving after its planned release is released at once
#             (decision late, counted). Loss and reordering are refused with this model (they
#             would break the drawn chain); duplication is allowed (the actuator drops copies).
#   trace     replay of a recorded trace, one record per packet in arrival order:
#               file: path, required. A ".bag" file is read for ProxyEvent messages on `topic`
#                 (intended_delay_s of each non-duplicate event; lost_* events are losses);
#                 anything else is CSV: a header naming a `delay_s` column (seconds >= 0) and
#                 optionally `lost` (0 or 1; delay_s may then be empty); '#' lines are comments,
#                 other columns are ignored. Absolute path, or relative to the node's working
#                 directory (use $(find ncs_compensation)/... in a launch file).
#               at_end: error | wrap, default error: what happens to packets after the last
#                 record. error: each is dropped (decision trace_exhausted); wrap: the trace
#                 starts again. Counted either way (trace_exhausted, trace_wraps).
#               topic: ProxyEvent topic in a bag, default proxy_events.
delay:
  model: age
  states: [1, 2, 3]
  transition_matrix:
    - [0.4, 0.6, 0.0]
    - [0.2, 0.3, 0.5]
    - [0.2, 0.3, 0.5]
  first_k: -4
  # initial_state: 1
# delay: {model: constant, delay_s: 0.12}
# delay: {model: iid, delays_s: [0.05, 0.3, 0.8], probabilities: [0.6, 0.3, 0.1]}
# delay:
#   model: markov
#   states_periods: [0.2, 1.0, 2.0]
#   transition_matrix: [[0.8, 0.2, 0.0], [0.3, 0.5, 0.2], [0.1, 0.4, 0.5]]
#   jitter_s: 0.02
# delay: {model: trace, file: /tmp/delays.csv, at_end: wrap}

# Packet loss, decided after the delay draw. Optional mapping; default {model: none}.
#   none
#   bernoulli        probability: loss probability per packet, [0, 1], required.
#   gilbert_elliott  two-state Markov loss, one step per packet, starting in the good state:
#                      p_good_to_bad: [0, 1], required; p_bad_to_good: [0, 1], required (the mean
#                        burst length in the bad state is 1/p_bad_to_good packets);
#                      loss_in_good: [0, 1], default 0; loss_in_bad: [0, 1], default 1.
# Lost packets give one ground-truth event (decision lost_bernoulli or lost_burst) and are counted.
loss:
  model: none
# loss: {model: bernoulli, probability: 0.05}
# loss: {model: gilbert_elliott, p_good_to_bad: 0.02, p_bad_to_good: 0.25}

# Duplication. Optional mapping; default probability 0.
#   probability: per delivered packet, [0, 1], required in the mapping.
#   extra_delay_s: seconds >= 0 after the original's release, default 0.
duplication:
  probability: 0.0
  extra_delay_s: 0.0

# Reordering: the packet is held back by extra_delay_s, so packets that arrive up to
# extra_delay_s later overtake it (decision reordered). Optional mapping; default probability 0.
#   probability: per delivered packet, [0, 1], required in the mapping.
#   extra_delay_s: seconds, > 0 when probability > 0.
reordering:
  probability: 0.0
  extra_delay_s: 0.0

# Ground truth: one event per scheduled copy or dropped packet (ProxyEvent on the node's topic):
#   stream, session, sequence, source_k (k or s), t_in; state (markov: state index; age: the age
#   r_eff applied at the target tick; iid: table index; trace: record index; none/constant: the
#   Gilbert-Elliott state 0 good / 1 bad; else -1); decision: forward | reordered | duplicate |
#   superseded | late | lost_bernoulli | lost_burst | lost_trace | trace_exhausted | rejected
#   (rejected: unusable packet, e.g. non-finite stamps; age model: a sample stamp more than 1 s
#   ahead of the arrival, stamp_check.h); intended_delay_s: the delay of this copy
#   from arrival to release as drawn (model delay + reordering hold + duplication extra), i.e.
#   t_out - t_in, NaN when dropped; t_out: planned release.
# Counters (reported by the node): arrived, forwarded, duplicated, reordered, lost_bernoulli,
#   lost_burst, lost_trace, trace_exhausted, lost_trace_end, trace_wraps, rejected, superseded,
#   late, released; at every instant arrived + duplicated = released + lost + in_flight.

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
#   drop fraction = new drops / new messages received (drops: rejected, rejected_bad_layout, dds_write_failures, dds_samples_lost (the emulated losses, lost_*, are the experiment and only reported as rates); messages: arrived),
#   deadline-miss fraction = new misses / new instants (misses: late; instants: released).
#   diagnostics/period_s: update period (s, 0.05..60, default 1.0).
#   diagnostics/drop_warn_fraction: WARN above this drop fraction (0..1, default 0.1).
#   diagnostics/drop_error_fraction: ERROR above it (drop_warn_fraction..1, default 0.5).
#   diagnostics/miss_warn_fraction: WARN above this deadline-miss fraction (0..1, default 0.0:
#     any miss).
#   diagnostics/miss_error_fraction: ERROR above it (miss_warn_fraction..1, default 0.1).
# diagnostics: {period_s: 1.0, drop_warn_fraction: 0.1, drop_error_fraction: 0.5,
#               miss_warn_fraction: 0.0, miss_error_fraction: 0.1}
