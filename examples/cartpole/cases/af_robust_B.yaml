# The baseline (docs/baseline.md): Åström–Furuta energy swing-up with LQR catch, robust tuning, start B.
# Same plant, limits (+-20 N), sampling (100 Hz) and measurements as the hierarchical controller;
# no computation delay (the law is evaluated on the measurement at once).
name: af_robust_B
version: 1
model: ../cartpole.yaml
duration: 10
sampling_period: 0.01
initial:
  x: 0.0
  phi: -pi/2
measurement:
  dofs: [x, phi]
controller:
  type: astrom_furuta
  tuning: robust

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Åström–Furuta (robust), start B"
  group: baseline                  # the report's table
  start: "B"
