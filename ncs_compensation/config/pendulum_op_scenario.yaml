# A pendulum held at 0.5 rad from hanging by a motor torque (an arm against gravity): the example
# of an operating point with u_op != 0 (docs/lab.md "Operating point"; paper_scenario.yaml is the
# manual of every key). Pendulum: m = 1 kg at l = 0.5 m, g = 9.81 m/s^2, viscous damping
# 0.5 1/s, theta'' = -(g/l) sin(theta) - 0.5 theta' + u / (m l^2), theta from hanging, u in N m.
# Equilibrium at theta = 0.5 rad: u_op = m g l sin(0.5) = 2.351524 N m. Linearized there:
# A = [[0, 1], [-(g/l) cos(0.5), -0.5]] = [[0, 1], [-17.217997, -0.5]], B = [[0], [1/(m l^2)]].
# K places the continuous closed loop at s^2 + 10.8 s + 36 (omega 6 rad/s, damping 0.9):
# k1 = (36 - 17.217997) / 4, k2 = (10.8 - 0.5) / 4.
name: "pendulum held at 0.5 rad (u_op = 2.35 N m), a 0.1 rad push at k = 50, T = 20 ms"

sampling_period_s: 0.02
actuator_phase: 0.5
steps: 300
warmup_steps: 4
seed: 1

plant:
  continuous: {A: [[0.0, 1.0], [-17.217997, -0.5]], B: [[0.0], [4.0]]}
  C: [[1.0, 0.0]]  # y = theta, rad from hanging
  # No structured uncertainty in the model.
  D: [[0.0], [0.0]]
  E1: [[0.0, 0.0]]
  E2: [[0.0]]

uncertainty:
  kind: zero

controller:
  K: [[4.6955, 2.575]]  # on the physical state (used as [K 0] on [x; u(k-1)])
  feedforward: auto
  m: 3
  horizon: 3

delay:
  states: [1, 2, 3]
  transition_matrix:
    - [0.4, 0.6, 0.0]
    - [0.2, 0.3, 0.5]
    - [0.2, 0.3, 0.5]

# Absolute, in rad from hanging: the operating point's angle.
setpoint:
  steps:
    - {k: 0, value: [0.5]}

# The plant pushed 0.1 rad off the set-point at k = 50 (1 s).
disturbances:
  - {k: 50, x: [0.1, 0.0]}

# theta = 0.5 rad, theta' = 0, held by u_op = m g l sin(0.5).
operating_point: {x: [0.5, 0.0], u: [2.351524]}
