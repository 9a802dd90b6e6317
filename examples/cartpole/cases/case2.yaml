# Case 2: faster, p21 = p41 = 120, p13 = -1, critical damping, no force limit; start A. Thesis: up in the 1st try, peak force about 100 N.
# Thesis section 6.1.3; run by `dyadic report cartpole` (docs/cartpole.md) or
# `dyadic simulate case2.yaml --out DIR`.
name: case2
version: 1
model: ../cartpole.yaml
duration: 20
sampling_period: 0.01
initial:
  x: 1.0
  phi: -pi/2               # pole hanging
actuator_limits: {u1: [~, ~]}   # no force limit
measurement:
  dofs: [x, phi]

controller:
  type: cartpole_hierarchical
  delay: 1                 # u computed for the state extrapolated to t + T takes effect at t + T (6.6)
  laws: {p21: 120, p22: 2*10.95445115, p41: 120, p42: 2*10.95445115, p13: -1}
