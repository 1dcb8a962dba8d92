# One sensor sample of the plant (docs/design.md §1). The sample index k is the clock of the loop;
# the stamps are carried and logged, never used to pick a control value.
Header header            # header.stamp = sampling instant t_k; roscpp overwrites header.seq
uint64 plant_session     # random id of this plant run; a restarted plant has a new one
uint64 sequence          # our own per-session sequence number, 0, 1, 2, ...
int64 k                  # sample index (negative during warm-up)
time sample_stamp        # t_k = t_0 + kT on the plant host
time send_stamp          # when the sensor published the sample
float64[] x              # X(k), n entries
float64[] u_prev         # input the plant actually used from t_(k-1) to t_k (empty for the first sample)
bool prev_deadline_miss  # u_prev is a held value: the actuator's value for k-1 was missing at t_k
uint64 deadline_misses   # cumulative count of such steps in this session
