# A lab-sized plant for the stability tool's benchmark and the T x m study (docs/benchmarks.md §5,
# docs/study.md): a double inverted pendulum on a cart, linearized upright, continuous model.
# Every key is described in paper_scenario.yaml. State x = [cart position m, pole 1 angle rad,
# pole 2 angle rad, cart velocity m/s, pole 1 rate rad/s, pole 2 rate rad/s], input: force on the
# cart, N. Cart 1.0 kg; uniform poles 0.3 kg x 0.6 m (lower) and 0.2 kg x 0.4 m (upper); g = 9.81.
# A, B from M q'' = G q + e1 u with the upright mass matrix M and gravity stiffness G.
name: "double inverted pendulum on a cart (6 states), T = 10 ms, P^r over ages {1,2,3}"
sampling_period_s: 0.01
actuator_phase: 0.0
steps: 300
warmup_steps: 4
seed: 1
plant:
  continuous:
    A:
      - [0, 0, 0, 1, 0, 0]
      - [0, 0, 0, 0, 1, 0]
      - [0, 0, 0, 0, 0, 1]
      - [0, -4.225846154, 0.4527692308, 0, 0, 0]
      - [0, 47.54076923, -17.35615385, 0, 0, 0]
      - [0, -91.11980769, 74.14096154, 0, 0, 0]
    B: [[0], [0], [0], [0.9230769231], [-2.051282051], [1.153846154]]
  C: [[1, 0, 0, 0, 0, 0]]
  # Uncertain pole accelerations (discrete model, per sample): rows of the two pole rates.
  D: [[0, 0], [0, 0], [0, 0], [0, 0], [0.01, 0], [0, 0.01]]
  E1: [[0, 5, 0, 0, 0, 0], [0, 0, 7, 0, 0, 0]]
  E2: [[0.1], [0.1]]
uncertainty:
  kind: random
  seed: 7
controller:
  # Discrete LQR for T = 10 ms (ZOH), Q = diag(10, 100, 100, 1, 1, 1), R = 1.
  K: [[2.697283567, -132.091786, 158.6021243, 4.837101369, -1.35629422, 19.23424661]]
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
