# Case 7: start B; measurement noise (6.17): sigma 0.1 pi rad, 0.1 pi rad/s, 0.1 m, 0.1 m/s; no sensor fusion (p = 1). Thesis: stabilised.
# Thesis section 6.1.3; run by `dyadic report cartpole` (docs/cartpole.md) or
# `dyadic simulate case7.yaml --out DIR`.
name: case7
version: 1
model: ../cartpole.yaml
duration: 20
sampling_period: 0.01
initial:
  x: 0.0
  phi: -pi/2               # pole hanging

measurement:
  dofs: [x, phi]
  noise: {x: {q: 0.1, qdot: 0.1}, phi: {q: 0.1*pi, qdot: 0.1*pi}}   # (6.17)
  seed: 1
controller:
  type: cartpole_hierarchical
  delay: 1                 # u computed for the state extrapolated to t + T takes effect at t + T (6.6)

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Case 7: noise (6.17), p = 1"
  group: noise                     # the report's table
  start: "B"
  thesis: "stabilised"             # the thesis' statement (section 6.1.3)
  note: >-                         # where and why ours differs
    with sigma = 0.1 pi rad (18 deg) on the measured angle the pole is balanced but leaves the +-10
    deg band now and then, so the strict criterion fails
