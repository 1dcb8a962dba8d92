# Control channel of the network_faults rostest, bursts case: no delay, Gilbert-Elliott loss
# bursts (mean burst 4 packets = H + 1, so some outlast the buffer), duplication (copy 3 ms
# later) and reordering (held back 25 ms: the next packet, 20 ms later, overtakes it).
seed: 21
delay: {model: none}
loss: {model: gilbert_elliott, p_good_to_bad: 0.05, p_bad_to_good: 0.25, loss_in_good: 0.0, loss_in_bad: 1.0}
duplication: {probability: 0.1, extra_delay_s: 0.003}
reordering: {probability: 0.1, extra_delay_s: 0.025}
