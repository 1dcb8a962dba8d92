# What the actuator applied at sample k (docs/design.md §1): one message per sampling instant.
# Version 2 (the field `fallback`); bags of version 1 (md5 4a33a2adec45329ad61ecf413cd8aba1) are
# read by bag_to_results and fit_delay_chain as they are, and `rosbag fix` upgrades them
# (migration_rules/AppliedControl.bmr; docs/reports.md "Older bags").
Header header            # header.stamp = actual actuation instant
uint64 plant_session
uint64 controller_session  # of the buffered packet (0 when none)
int64 k                  # sample index
float64[] u              # value applied during [t_k, t_k+1), q entries
int64 age                # r_k = k - source_k, the paper's Markov delay; -1 when no packet yet
int64 source_k           # s of the buffered packet
bool held                # the buffer held its last value (r_k > H, or no packet yet)
bool deadline_miss       # the actuator tick came too late for instant k
bool clipped             # some entry of u was clipped to the actuator's [u_min, u_max]
bool safe_state          # u is the safe command (a fallback, or the plant's samples missing)
# What replaced the buffer's value after hold_timeout_s without a packet of age <= H (the
# actuator's `fallback`, config/actuator.yaml): FALLBACK_NONE while u is the buffer's.
uint8 fallback
uint8 FALLBACK_NONE=0            # u from the buffer (held within hold_timeout_s: held is set)
uint8 FALLBACK_SAFE_COMMAND=1    # u = safe_command (safe_state is set)
uint8 FALLBACK_HOLD_LAST=2       # u = the value output last
uint8 FALLBACK_LOCAL_FEEDBACK=3  # u = -K_fb x(k) from the plant's own measurement of instant k
