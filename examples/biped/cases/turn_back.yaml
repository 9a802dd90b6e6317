# The biped walking forwards at 0.5 m/s, then turning to walk backwards: the demand falls linearly
# from 0.5 m/s at 8 s to -0.3 m/s at 14 s (beyond the thesis: docs/biped.md, "Stopping and walking
# backwards"; the issue's smooth changes of the demand through 0). From walk_0.5's standing start.
# Format: docs/scenario-format.md.
name: turn_back
version: 1
model: ../biped.yaml

duration: 30                        # [s]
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
  velocity: [[0, 0.5], [8, 0.5], [14, -0.3]]   # [t s, m/s]: forwards, then a smooth turn to backwards
  delay: 1                          # u computed for t + T (6.6) takes effect one period later

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Turning from 0.5 m/s forwards to -0.3 m/s backwards over 8-14 s (beyond the thesis)"
