# The paper's age chain (from the scenario) on the control channel, switching at k = 1500 to a
# worse network: age 3 becomes sticky (docs/monitor.md, delay_monitor.test).
delay:
  model: age
  switch_at_k: 1500
  switch_transition_matrix:
    - [0.3, 0.7, 0.0]
    - [0.1, 0.3, 0.6]
    - [0.1, 0.2, 0.7]
