# Terrain (issue 12): simbicon.yaml (the SIMBICON baseline, native plant, 1 kHz, from the standing
# start of walk_0.5.yaml at x = 0) over a 5 % slope up from x = 2 m to 32 m (1.5 m rise), flat beyond.
# Results: docs/biped.md, "Terrain".
name: simbicon_slope_up_5pct
version: 1
model: ../biped.yaml

duration: 30                        # [s]
sampling_period: 0.001              # [s] 1 kHz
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

output: {csv_every: 10}             # a time-series row every 10 ms

ground:                             # docs/scenario-format.md, "ground"; the controller is told nothing of it
  profile: [[2.0, 0], [32.0, 1.5]]

controller:
  type: simbicon                    # the defaults (SimbiconOptions::walk)
