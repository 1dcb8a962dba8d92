# Control channel of the lifecycle rostest: every packet delayed by 25 ms (1.25 T at T = 20 ms),
# so the actuator applies ages 1 (2 under load), and a packet is in flight when a node is killed.
delay: {model: constant, delay_s: 0.025}
