# The example lab plant (ncs_plant cartpole_node; docs/lab.md "Your own plant"): the cart-pole
# regulated upright after a push, over the paper's age chain. Keys as in paper_scenario.yaml (the
# manual of every scenario key). State x = [p, phi, p_dot, phi_dot] (cart m, pole angle from
# upright rad, rates), input the cart force F (N), output y = phi.
#
# How the numbers were computed (ncs_plant/test/test_cartpole.cpp, ExampleScenarioIsTheDiscretized-
# Linearization, prints them and checks this file against them): the exact Jacobians of the
# nonlinear plant at the upright rest (M = 1 kg, m = 0.1 kg, l = 0.5 m, g = 9.81 m/s^2:
# cartPoleLinearization), discretized by zero-order hold for T = 0.05 s (exponential of
# [[A, B], [0, 0]] T: zeroOrderHold), and the discrete LQR gain for Q = diag(1, 10, 1, 1),
# R = 1 (Riccati iteration). Rounded to 10 significant digits. R = 1 rather than a faster gain:
# the compensated loop predicts with (A - BK)^r X(s) (eq. 8), which a push makes inexact; with
# R = 0.1 it loses the pole over ages up to 3 (T = 50 ms), with R = 1 it regulates.

name: "cart-pole example (lab): upright regulation after a push, P^r over ages {1,2,3}, T = 50 ms"

sampling_period_s: 0.05

# 0: the actuator outputs U(k|s) at t_k from the packets that arrived before t_k (ages >= 1), so
# the zero-order-hold model above is exact for a plant that acts on the command at once.
actuator_phase: 0.0

# 8 s of logged samples; the push (cartpole_node disturbance_after_s) comes at about k = 36.
steps: 160
warmup_steps: 4
seed: 1

plant:
  A:
    - [1, -0.0009002119028, 0.05, -1.498381523e-05]
    - [0, 1.019804662, 0, 0.05032964394]
    - [0, -0.03612686393, 1, -0.0009002119028]
    - [0, 0.7947910064, 0, 1.019804662]
  B: [[0.001219786109], [-0.001835294399], [0.04880241534], [-0.07365313747]]
  C: [[0, 1, 0, 0]]
  # No structured uncertainty in the controller's model (the nonlinearity is the mismatch).
  D: [[0], [0], [0], [0]]
  E1: [[0, 0, 0, 0]]
  E2: [[0]]

uncertainty:
  kind: zero

controller:
  K: [[-0.7834163546, -28.03788001, -1.835313825, -7.146046249]]
  feedforward: auto
  m: 3
  horizon: 3

# The paper's age chain (paper_scenario.yaml), realised on the control channel by the delay
# proxy's age model (proxy_paper_age.yaml), seeded: the same ages for every variant.
delay:
  states: [1, 2, 3]
  transition_matrix:
    - [0.4, 0.6, 0.0]
    - [0.2, 0.3, 0.5]
    - [0.2, 0.3, 0.5]

# Regulation: the set-point is 0 (upright).
setpoint:
  steps:
    - {k: 0, value: [0.0]}
