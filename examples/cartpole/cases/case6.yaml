# Case 6: start B; the controller's model has m1 = 0.55, m2 = 0.145, l = 1.45 (45 % errors). Thesis: stable, weakly damped; 50 % errors fail.
# Thesis section 6.1.3; run by `dyadic report cartpole` (docs/cartpole.md) or
# `dyadic simulate case6.yaml --out DIR`.
name: case6
version: 1
model: ../cartpole.yaml
duration: 20
sampling_period: 0.01
initial:
  x: 0.0
  phi: -pi/2               # pole hanging
controller_model: case6_controller_model.yaml
measurement:
  dofs: [x, phi]

controller:
  type: cartpole_hierarchical
  delay: 1                 # u computed for the state extrapolated to t + T takes effect at t + T (6.6)

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Case 6: model errors 45 %"
  group: parameters                # the report's table
  start: "B"
  thesis: "stable, weakly damped (50 % fails)"  # the thesis' statement (section 6.1.3)
