# walk_back_0.4 on the MuJoCo plant, with walk_0.5_mujoco.yaml's debounced switches (beyond the
# thesis: docs/biped.md, "Stopping and walking backwards", where it says why this falls within
# 3 s on MuJoCo while the native plant walks it). Format: docs/scenario-format.md.
name: walk_back_0.4_mujoco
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
  velocity: -0.4                    # [m/s] the demanded horizontal torso velocity (backwards)
  delay: 1                          # u computed for t + T (6.6) takes effect one period later

report:                            # dyadic report (docs/scenario-format.md, "report")
  title: "Walking backwards, demanded -0.4 m/s, on the MuJoCo plant (beyond the thesis)"
