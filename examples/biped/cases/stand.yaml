# The biped standing still for 20 s under its hierarchical controller (demanded velocity 0), from the
# standing posture. Format: docs/scenario-format.md; the controller: docs/biped.md.
#
# Posture (as examples/scenarios/biped_standing.yaml): both feet flat side by side (they overlap in
# the plane), knees bent by 0.1 rad, shanks leaning forward by 0.15 rad, torso upright.
name: stand
version: 1
model: ../biped.yaml

duration: 20                        # [s]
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
  type: biped_hierarchical
  velocity: 0                       # [m/s] stand still
  delay: 1                          # u computed for t + T (6.6) takes effect one period later

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Standing, demanded velocity 0"
