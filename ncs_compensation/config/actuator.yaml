# actuator_node private parameters (~). The loop timing (T, θ = actuator_phase, H, q) comes from
# the scenario under `scenario` (searched upwards from the node's namespace, see
# paper_scenario.yaml). Topics: subscribes `control` (ControlPacket) and `measurement` (the local
# plant's samples: grid and plant session), publishes `applied` (AppliedControl, one per instant)
# and `~counters` (Counters, 1 Hz and at shutdown). Unknown keys are refused.

# compensated: apply U(k|s) from the buffer, hold the last value when the age exceeds H
# (paper eq. 9, Sec. 3.3). uncompensated: apply U(s|s) whatever the age (eq. 5).
# Default compensated.
mode: compensated

# Stop ticking when no plant sample arrived for this many periods (>= 1, default 5): the plant
# stopped; ticking resumes, re-anchored, when a plant (session) publishes again.
plant_silence_periods: 5
