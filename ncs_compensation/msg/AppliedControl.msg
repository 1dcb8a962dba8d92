# What the actuator applied at sample k (docs/design.md §1): one message per sampling instant.
Header header            # header.stamp = actual actuation instant
uint64 plant_session
uint64 controller_session  # of the buffered packet (0 when none)
int64 k                  # sample index
float64[] u              # value applied during [t_k, t_k+1), q entries
int64 age                # r_k = k - source_k, the paper's Markov delay; -1 when no packet yet
int64 source_k           # s of the buffered packet
bool held                # hold-last was used (r_k > H, or no packet yet)
bool deadline_miss       # the actuator tick came too late for instant k
bool clipped             # some entry of u was clipped to the actuator's [u_min, u_max]
bool safe_state          # u is the safe command: no packet with age <= H applied for hold_timeout_s
