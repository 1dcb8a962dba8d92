# Both channels of the lifecycle rostest's plant restart (the launch file sets the measurement
# channel's delay to 0): 25 ms delay, and 10 % of the packets held back 3 s more (always
# overtaken: dropped as older), so that when the plant is killed and restarted at once (about
# 1 s until its first sample), old-session measurements and packets are still in the proxies.
seed: 41
delay: {model: constant, delay_s: 0.025}
reordering: {probability: 0.1, extra_delay_s: 3.0}
