# Case 8: case 7 with sensor fusion p = 0.4 (6.6). Thesis: stabilised, much closer to the noise-free case.
# Thesis section 6.1.3; run by `dyadic report cartpole` (docs/cartpole.md) or
# `dyadic simulate case8.yaml --out DIR`.
name: case8
version: 1
model: ../cartpole.yaml
duration: 20
sampling_period: 0.01
initial:
  x: 0.0
  phi: -pi/2               # pole hanging

measurement:
  dofs: [x, phi]
  noise: {x: {q: 0.1, qdot: 0.1}, phi: {q: 0.1*pi, qdot: 0.1*pi}}   # (6.17)
  seed: 1
controller:
  type: cartpole_hierarchical
  delay: 1                 # u computed for the state extrapolated to t + T takes effect at t + T (6.6)
  fusion: 0.4               # p of (6.6) for every measured coordinate and rate

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Case 8: noise (6.17), p = 0.4"
  group: noise                     # the report's table
  start: "B"
  thesis: "stabilised, closer to the noise-free case"  # the thesis' statement (section 6.1.3)
  note: >-                         # where and why ours differs
    in this seed the cart drifts to the end stop and the pole falls; over seeds 1-20 p = 0.4 keeps
    the band (99 % of the last 5 s) in as many seeds as p = 1 (14 of 20) though it halves the rate
    and angle errors: (6.6) with a fixed p passes the noise below about 8 Hz unchanged, and the
    prediction's part of the rate error is small (the report's fusion experiment); without noise
    p = 0.4 swings up as p = 1 does (1.38 s)
