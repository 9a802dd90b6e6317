# Case 4: nominal controller, start B (pole hanging at the origin). Thesis: stabilised.
# Thesis section 6.1.3; run by `dyadic report cartpole` (docs/cartpole.md) or
# `dyadic simulate case4.yaml --out DIR`.
name: case4
version: 1
model: ../cartpole.yaml
duration: 20
sampling_period: 0.01
initial:
  x: 0.0
  phi: -pi/2               # pole hanging

measurement:
  dofs: [x, phi]

controller:
  type: cartpole_hierarchical
  delay: 1                 # u computed for the state extrapolated to t + T takes effect at t + T (6.6)

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Case 4: nominal, start B"
  group: start                     # the report's table
  groups: [parameters, noise, sampling]  # its tables also show it
  start: "B"
  thesis: "stabilised"             # the thesis' statement (section 6.1.3)
