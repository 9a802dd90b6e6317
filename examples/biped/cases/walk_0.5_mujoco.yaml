# walk_0.5 for the MuJoCo plant (`dyadic simulate walk_0.5_mujoco.yaml` runs it there; `--plant
# native` runs it on the native plant instead, with a line on stderr saying so): the same
# robot, start and controller, with debounced contact switches. MuJoCo's soft contacts chatter: a
# loaded foot's ball leaves the ground by micrometres every other sample, and a landing ball
# bounces off between samples, so undebounced switches flicker and the estimate and the boundary
# flags with them (docs/biped.md, "On the MuJoCo plant"). A touch is taken at once (a ball that
# bounces has landed) and a release only once it has lasted two samples. On the native plant
# (rigid contacts) the debounce only delays each lift-off by a sample; walk_0.5 there keeps the
# switches as read.
name: walk_0.5_mujoco
version: 1
model: ../biped.yaml

duration: 30                        # [s]
sampling_period: 0.01               # [s] 100 Hz (section 6.2.1)
stop_after_fall: 0.5                # [s] a fall ends the run 0.5 s later (what a fallen robot does is no walk)
plant: {backend: mujoco}

initial:
  ball_r.2.t1: 0.2                  # foot centres at x = 0
  ball_l.2.t1: 0.2
  knee_r: 0.1
  knee_l: 0.1
  ankle_r: -0.15
  ankle_l: -0.15
  hip_r: 0.05
  hip_l: 0.05
  elbow_1: -0.2
  elbow_2: -0.2

measurement:                        # what the thesis' robot measures: the actuated joints (+ contact switches)
  dofs: [hip_r, knee_r, ankle_r, hip_l, knee_l, ankle_l, shoulder_1, elbow_1, shoulder_2, elbow_2]
  contact_debounce: {on: 1, off: 2} # a touch at once, a release after two samples (MuJoCo's contacts chatter)

controller:
  type: biped_hierarchical
  velocity: 0.5                     # [m/s] the demanded horizontal torso velocity
  delay: 1                          # u computed for t + T (6.6) takes effect one period later
