# Case 10: start B, sampling interval 0.06 s. Thesis: stabilised (0.07 s fails).
# Thesis section 6.1.3; run by `dyadic report cartpole` (docs/cartpole.md) or
# `dyadic simulate case10.yaml --out DIR`.
name: case10
version: 1
model: ../cartpole.yaml
duration: 20
sampling_period: 0.06
initial:
  x: 0.0
  phi: -pi/2               # pole hanging

measurement:
  dofs: [x, phi]

controller:
  type: cartpole_hierarchical
  delay: 1                 # u computed for the state extrapolated to t + T takes effect at t + T (6.6)

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Case 10: sampling 0.06 s"
  group: sampling                  # the report's table
  start: "B"
  thesis: "stabilised (0.07 s fails)"  # the thesis' statement (section 6.1.3)
