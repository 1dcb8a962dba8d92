# The example cart-pole (config/cartpole_scenario.yaml, whose keys and plant this is) at T = 60 ms
# with the faster delay-free LQR gain Q = diag(1, 10, 1, 1), R = 0.1: the case of lab_loop.test
# where the paper's compensation loses the pole after the push and the consistent actuator holds
# it (docs/lab.md "Consistent mode on the example plant"). A, B: zero-order hold of the
# linearization for T = 0.06 s; K: discrete LQR; both computed by tests/bench/bench_cartpole.py
# (its linearization, zero_order_hold and dlqr), rounded to 10 significant digits.
name: "cart-pole, T = 60 ms, LQR R = 0.1: compensated falls, consistent holds (lab_loop.test)"
sampling_period_s: 0.06
actuator_phase: 0.0
# 4.8 s of logged samples; the push (1.5 s after the first command) comes at about k = 21.
steps: 80
warmup_steps: 4
seed: 1
plant:
  A:
    - [1, -0.001298181489, 0.06, -2.591452827e-05]
    - [0, 1.028559993, 0, 0.06057011962]
    - [0, -0.04347752733, 1, -0.001298181489]
    - [0, 0.9565056012, 0, 1.028559993]
  B: [[0.001756665878], [-0.002646649314], [0.05857450907], [-0.08863919945]]
  C: [[0, 1, 0, 0]]
  D: [[0], [0], [0], [0]]
  E1: [[0, 0, 0, 0]]
  E2: [[0]]
uncertainty:
  kind: zero
controller:
  K: [[-2.14095549, -38.39231979, -4.078140893, -9.909341789]]
  feedforward: auto
  m: 3
  horizon: 3
delay:
  states: [1, 2, 3]
  transition_matrix:
    - [0.4, 0.6, 0.0]
    - [0.2, 0.3, 0.5]
    - [0.2, 0.3, 0.5]
setpoint:
  steps:
    - {k: 0, value: [0.0]}
