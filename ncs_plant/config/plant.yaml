# plant_node private parameters (~). The plant itself (A, B, C, D, E1, E2, F(k)), T, the warm-up
# W and the run length N come from the scenario under `scenario` (searched upwards from the node's
# namespace; see ncs_compensation/config/paper_scenario.yaml). Topics: publishes `measurement`
# (Measurement at t_k), subscribes `applied` (AppliedControl), publishes `~counters`.

# Seconds to wait, once the local connections are up, before the first sample k = -W (>= 0,
# default 1.0): lets the rest of the loop (proxies, controller) connect.
start_delay_s: 1.0

# Seconds to wait for the subscribers below before starting anyway with a warning (> 0,
# default 30).
connection_timeout_s: 30.0

# Number of subscribers of `measurement` to wait for (>= 0, default 2: the controller or its
# proxy, and the local actuator). The plant also waits for a publisher of `applied`.
expected_subscribers: 2
