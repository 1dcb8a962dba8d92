# A set-point received on controller_node's `setpoint` topic, as the controller used it
# (docs/lab_model.md "Set-point from a topic"): h(t) = value for every t >= from_k, replacing the
# scenario's schedule. Published latched on the controller's ~setpoint_used; the run logger and
# bag_to_results apply it to the h column of trajectory.csv.
Header header              # header.stamp = when the controller first predicted with it
uint64 controller_session  # the controller's session id (as in its ControlPacket)
int64 from_k               # s of the first measurement predicted from with this value
float64[] value            # the set-point, p entries
