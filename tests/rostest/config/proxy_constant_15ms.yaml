# The measurement channel of operating_point.test: every packet 15 ms late, so at T = 20 ms and
# actuator_phase 0.5 the first packet reaches the actuator after its first tick (t_k + 10 ms) and
# the start runs on the value before any packet (the bumpless start). See
# ncs_compensation/config/delay_proxy.yaml for every key.
delay: {model: constant, delay_s: 0.015}
