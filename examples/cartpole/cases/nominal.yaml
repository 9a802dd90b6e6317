# Nominal: Table 6.3, start A (pole hanging, cart 1 m right of the origin), +-20 N, 100 Hz, exact measurements.
# Thesis section 6.1.3; run by `dyadic report cartpole` (docs/cartpole.md) or
# `dyadic simulate nominal.yaml --out DIR`.
name: nominal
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

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Nominal (Table 6.3), start A"
  group: tuning                    # the report's table
  start: "A"
  thesis: "tuned case"             # the thesis' statement (section 6.1.3)
