# Control channel of the lifecycle rostest's in-flight restart: 25 ms delay, and 20 % of the
# packets held back 1 s more (always overtaken: dropped as older), so that when the controller is
# killed and restarted at once, old-session packets are still in the proxy when new ones arrive.
seed: 31
delay: {model: constant, delay_s: 0.025}
reordering: {probability: 0.2, extra_delay_s: 1.0}
