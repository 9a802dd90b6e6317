# Case 3: case 2 with the +-20 N limit (the demand is clipped); start A. Thesis: one more fall, peak demand about 200 N.
# Thesis section 6.1.3; run by `dyadic report cartpole` (docs/cartpole.md) or
# `dyadic simulate case3.yaml --out DIR`.
name: case3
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
  laws: {p21: 120, p22: 2*10.95445115, p41: 120, p42: 2*10.95445115, p13: -1}

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Case 3: case 2 with +-20 N (clipped)"
  group: tuning                    # the report's table
  start: "A"
  thesis: "one more fall, peak demand about 200 N"  # the thesis' statement (section 6.1.3)
  thesis_numbers: {tries: 2, peak_force: 200}  # compared with ours
  tolerance: {peak_force: 0.5}     # relative: |ours / thesis - 1| <= 0.5
