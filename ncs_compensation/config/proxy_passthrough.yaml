# A delay proxy that forwards every packet at once: the measurement channel of the paper
# scenario (the paper's age chain is realized on the control channel). `stream` is set by the
# launch file; T and θ come from the scenario. See delay_proxy.yaml for every key.
delay: {model: none}
