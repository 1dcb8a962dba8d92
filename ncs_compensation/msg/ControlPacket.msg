# The controller's prediction from measurement s: U(s..s+H|s), eq. (7), (8) (docs/design.md §1).
Header header            # header.stamp = send time; roscpp overwrites header.seq
uint64 plant_session     # copied from the measurement
uint64 controller_session  # random id of this controller process
uint64 sequence          # our own per-session sequence number
int64 source_k           # s, the sample index of the measurement
time sample_stamp        # t_s copied from the measurement, never rewritten
time send_stamp          # when the controller published the packet
uint32 inputs            # q
uint32 horizon           # H; u holds q*(H+1) values
float64[] u              # column-major: u[j*q + i] = U_i(s+j|s), j = 0..H
