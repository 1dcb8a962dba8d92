# controller_node has no private parameters (an unknown ~key is refused). It reads the plant's
# nominal model A, B, the gain K, the feed-forward N, the horizon H and the set-point schedule from
# the scenario under `scenario` (searched upwards from the node's namespace; see
# paper_scenario.yaml). Topics: subscribes `measurement` (Measurement, tcpNoDelay), publishes
# `control` (ControlPacket: U(s..s+H|s) with the measurement's s, plant session and sample stamp)
# and `~counters` (measurements accepted / new_session / older / duplicate / malformed /
# stale_session, packets published).
{}
