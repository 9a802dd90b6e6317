# Terrain (issue 12): walk_0.5.yaml (the hierarchical controller at 0.5 m/s, native plant, from the
# standing start at x = 0) over a 3 cm step up at x = 2 m (a 1 cm long ramp).
# Results: docs/biped.md, "Terrain".
name: step_up_3cm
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

ground:                             # docs/scenario-format.md, "ground"; the controller is told nothing of it
  profile: [[2.0, 0], [2.01, 0.03]]

controller:
  type: biped_hierarchical
  velocity: 0.5                     # [m/s] the demanded horizontal torso velocity
  delay: 1                          # u computed for t + T (6.6) takes effect one period later

