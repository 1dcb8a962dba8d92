# One loop packet as its receiver saw it (docs/results_contract.md: <variant>/receipts.csv): the
# controller for the measurement stream, the actuator for the control stream. Joined by (session,
# sequence) with the sender's numbering and the delay proxy's ProxyEvent ground truth, it accounts
# for every packet sent (docs/testing.md "Reliability").
Header header            # header.stamp = receipt time
string stream            # "measurement" or "control"
uint64 session           # the sender's session id (plant_session or controller_session)
uint64 sequence          # the sender's own sequence number
int64 source_k           # sample index the packet belongs to (k or s)
time t_received          # when the receiver's callback got it (receiver's clock)
string verdict           # accepted, or the drop reason the receiver counted (its ~counters name)
