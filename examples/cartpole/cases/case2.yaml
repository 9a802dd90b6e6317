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

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Case 2: p21 = p41 = 120, p13 = -1, no force limit"
  group: tuning                    # the report's table
  start: "A"
  thesis: "up in the 1st try, peak force about 100 N"  # the thesis' statement (section 6.1.3)
  thesis_numbers: {tries: 1, peak_force: 100}  # compared with ours
  tolerance: {peak_force: 0.5}     # relative: |ours / thesis - 1| <= 0.5
  note: >-                         # where and why ours differs
    without the limit, in the plant and in the controller's model alike, the pole comes up, but
    after 10 upward passes and with demands to about 1660 N where the thesis needs one try and about
    100 N; why ours demands so much more is not yet measured (until session 6 the scenario lifted
    the limit for the plant only, and the controller, still predicting the clipped force, never
    brought the pole up)
