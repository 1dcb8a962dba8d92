# Measurement channel for the proxy_models rostest: i.i.d. delay table and Gilbert-Elliott loss.
seed: 12
delay:
  model: iid
  delays_s: [0.001, 0.005, 0.011]
  probabilities: [0.5, 0.3, 0.2]
loss: {model: gilbert_elliott, p_good_to_bad: 0.05, p_bad_to_good: 0.3, loss_in_good: 0.0, loss_in_bad: 0.8}
