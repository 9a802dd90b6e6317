# The SIMBICON baseline (Yin, Loken & van de Panne 2007) walking the biped on the native plant at
# 1 kHz, from the standing start of walk_0.5.yaml. Format: docs/scenario-format.md; the controller:
# docs/biped.md, "The SIMBICON baseline" (src/dyadic/control/simbicon.hpp).
#
# A full-state baseline: it measures every dof of the model (the measurement's default), unlike the
# hierarchical controller (walk_0.5.yaml), which sees only the ten joints and the contact switches.
#
# Posture (as walk_0.5.yaml): both feet flat side by side (they overlap in the plane), knees bent by
# 0.1 rad, shanks leaning forward by 0.15 rad, torso upright, at rest.
name: simbicon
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

controller:
  type: simbicon                    # the defaults (SimbiconOptions::walk)
