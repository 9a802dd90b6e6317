# The biped without a controller (u = 0) from the standing posture of stand.yaml: the joints fold and
# it collapses within half a second. Not a thesis case: the reference of `dyadic report biped` for
# what a fall looks like in the walk scores (fell, t_fall, fall_cause). Format:
# docs/scenario-format.md.
name: passive
version: 1
model: ../biped.yaml

duration: 3                         # [s]
sampling_period: 0.01               # [s] 100 Hz (section 6.2.1)
stop_after_fall: 0.5                # [s] a fall ends the run 0.5 s later (what a fallen robot does is no walk)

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

controller:
  type: zero

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "No controller (u = 0): the reference of the fall detection"
