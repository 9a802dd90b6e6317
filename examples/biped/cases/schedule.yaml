# The biped under a velocity schedule: 0 -> 0.5 -> 1.0 -> 0.3 m/s with smooth (linear) changes, from
# a standing start (issue: the walking biped). Format: docs/scenario-format.md; docs/biped.md.
name: schedule
version: 1
model: ../biped.yaml

duration: 40                        # [s]
sampling_period: 0.01               # [s] 100 Hz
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

measurement:
  dofs: [hip_r, knee_r, ankle_r, hip_l, knee_l, ankle_l, shoulder_1, elbow_1, shoulder_2, elbow_2]

controller:
  type: biped_hierarchical
  velocity: [[0, 0], [2, 0], [6, 0.5], [14, 0.5], [18, 1.0], [26, 1.0], [30, 0.3]]   # [t s, m/s]
  delay: 1

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Velocity schedule 0 -> 0.5 -> 1.0 -> 0.3 m/s"
