# An experiment, not the thesis' robot: walk_0.5 with every contact dof (the feet's position and
# rotation on the ground) measured as well as the ten joints, so the estimate cannot break at a
# landing, and two of our options (docs/biped.md, "Why it does not walk yet"): the dynamical task's
# rows weighted 100 (dynamics_d1) and a foot in the air levelled with stiffness 30 (foot_level_k).
# It separates the coordination level's walking from the estimate's: with the thesis' sensors the
# same controller falls at about 2 s. It predates the lift-off changes of session 7 (knee_flex,
# release_force, friction_margin, is_hysteresis on by default), which are switched off here: with them this
# experiment falls at 2.5 s (docs/biped.md).
name: walk_0.5_contact_sensing
version: 1
model: ../../biped.yaml

duration: 12                        # [s]
sampling_period: 0.01               # [s]

initial:
  ball_r.2.t1: 0.2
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
  dofs: [hip_r, knee_r, ankle_r, hip_l, knee_l, ankle_l, shoulder_1, elbow_1, shoulder_2, elbow_2,
         ball_r.2.r1, ball_r.2.t1, ball_r.2.t2, heel_r.2.r1, heel_r.2.t1, heel_r.2.t2,
         ball_l.2.r1, ball_l.2.t1, ball_l.2.t2, heel_l.2.r1, heel_l.2.t1, heel_l.2.t2]

controller:
  type: biped_hierarchical
  velocity: 0.5
  dynamics_d1: 100
  foot_level_k: 30
  knee_flex: 0
  release_force: 0
  friction_margin: 0
  is_hysteresis: 0
  delay: 1
