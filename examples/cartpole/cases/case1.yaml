# Case 1: slower rotation and vertical response, p21 = p41 = 10, p13 = -0.5, critical damping; start A, +-20 N. Thesis: up in the 3rd try.
# Thesis section 6.1.3; run by `dyadic report cartpole` (docs/cartpole.md) or
# `dyadic simulate case1.yaml --out DIR`.
name: case1
version: 1
model: ../cartpole.yaml
duration: 20
sampling_period: 0.01
initial:
  x: 1.0
  phi: -pi/2               # pole hanging

measurement:
  dofs: [x, phi]

controller:
  type: cartpole_hierarchical
  delay: 1                 # u computed for the state extrapolated to t + T takes effect at t + T (6.6)
  laws: {p21: 10, p22: 2*3.16227766, p41: 10, p42: 2*3.16227766, p13: -0.5}

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Case 1: p21 = p41 = 10, p13 = -0.5"
  group: tuning                    # the report's table
  start: "A"
  thesis: "up in the 3rd try"      # the thesis' statement (section 6.1.3)
  thesis_numbers: {tries: 3}       # compared with ours
