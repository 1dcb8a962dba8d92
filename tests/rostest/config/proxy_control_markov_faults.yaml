# Control channel for the proxy_models rostest: Markov per-packet delays with jitter, Bernoulli
# loss, duplication and reordering all at once (stream, T and θ are set by the launch/scenario).
seed: 11
delay:
  model: markov
  states_periods: [0.2, 1.2, 2.2]
  transition_matrix:
    - [0.6, 0.3, 0.1]
    - [0.2, 0.6, 0.2]
    - [0.1, 0.4, 0.5]
  jitter_s: 0.004
loss: {model: bernoulli, probability: 0.1}
duplication: {probability: 0.1, extra_delay_s: 0.003}
reordering: {probability: 0.1, extra_delay_s: 0.03}
