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
    fusing the rates (p = 0.4 on theta', sdot') lets the pole fall again in some noise seeds (here
    seed 1; 1 of 4 seeds in our runs), fusing only the positions keeps it up in all four (96-100 %
    in band, rms 3-5 deg, as p = 1): our rate estimate extrapolated with the predicted accelerations
    is not the improvement the thesis found; without noise p = 0.4 swings up as p = 1 does (1.38 s)
