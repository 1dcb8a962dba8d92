# Control channel of the network_faults rostest, collapse case: trace replay of
# trace_collapse.csv (the launch file sets delay/file to its absolute path). A run of N = 300
# sends N + W + 1 = 305 packets, fewer than the 400 records.
delay: {model: trace, at_end: error}
