# Case 5: start B; the controller's model has m1 = 0.8, m2 = 0.12, l = 1.2 (20 % errors, worst direction). Thesis: stable.
# Thesis section 6.1.3; run by `dyadic report cartpole` (docs/cartpole.md) or
# `dyadic simulate case5.yaml --out DIR`.
name: case5
version: 1
model: ../cartpole.yaml
duration: 20
sampling_period: 0.01
initial:
  x: 0.0
  phi: -pi/2               # pole hanging
controller_model: case5_controller_model.yaml
measurement:
  dofs: [x, phi]

controller:
  type: cartpole_hierarchical
  delay: 1                 # u computed for the state extrapolated to t + T takes effect at t + T (6.6)

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Case 5: model errors 20 %"
  group: parameters                # the report's table
  start: "B"
  thesis: "stable"                 # the thesis' statement (section 6.1.3)
