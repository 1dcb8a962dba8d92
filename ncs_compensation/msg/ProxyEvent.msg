# Ground truth of the delay proxy: one message per packet copy the proxy decided on (docs/delay_proxy.md).
Header header            # header.stamp = when the event was published
string stream            # "measurement" or "control"
uint64 session           # the sender's session id (plant_session or controller_session)
uint64 sequence          # the sender's own sequence number
int64 source_k           # sample index the packet belongs to (k or s)
time t_in                # arrival at the proxy
int32 state              # delay model state when the packet arrived (-1 when the model has none)
string decision          # forward | duplicate | lost_bernoulli | lost_burst | ... (see delay_proxy.yaml)
float64 intended_delay_s # the delay the model drew (NaN when lost)
time t_out               # release instant (zero when lost); set when actually released
