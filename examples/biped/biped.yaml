# The 11-body planar walking robot, the second benchmark of the thesis (section 6.2.1,
# Figs. 6.22, 6.26, Tables 6.4-6.7). Format: docs/model-format.md.
#
# Every hinge has the form (6.18)
#     {S'_a | s'_a} = {a'_a2 + i b'_a2_3 e3 | s'_a2} {1 | s'_a1}
# i.e. link 1 = fixed with offset s'_a1 (acts first, on beta's coordinates), link 2 = pin about
# e3 with offset s'_a2 (attached to alpha) and, for the feet, two slides.
#
# Structure. Fig. 6.26 (the interconnection graph) is missing from the text; this is our reading
# of Table 6.5, checked on the hip (hinge 1: s'_11 = 0.32 e2, s'_12 = 0.225 e2, alpha = thigh,
# beta = torso, so the torso centre is 0.32 above the hip and the hip 0.225 above the thigh centre):
#   body 1 torso; 2, 3, 4 right thigh, shank, foot; 5, 6, 7 left thigh, shank, foot;
#   8, 9 upper arm and forearm of one arm, 10, 11 of the other.
#   hinge 1 hip r      alpha = thigh_r (2)  beta = torso (1)
#   hinge 2 knee r     alpha = shank_r (3)  beta = thigh_r (2)
#   hinge 3 ankle r    alpha = foot_r (4)   beta = shank_r (3)
#   hinge 4 ball r     alpha = ground       beta = foot_r (4)   contact of the ball of the foot
#   hinge 5 heel r     alpha = ground       beta = foot_r (4)   contact of the heel
#   hinges 6-10        the same for the left leg (bodies 5, 6, 7)
#   hinge 11 shoulder  alpha = upper arm (8)  beta = torso (1)
#   hinge 12 elbow     alpha = forearm (9)    beta = upper arm (8)
#   hinges 13, 14      the same for the other arm (bodies 10, 11)
# The contact hinges 4, 5, 9, 10 end at the ground: link 2 holds the pin and the slides
# s'_a2_1 e1 (tangential, Coulomb friction) and s'_a2_2 e2 (normal, unilateral, surface at 0),
# expressed in the ground frame: the contact point is at (s'_a2_1 - 0.1, s'_a2_2) in the world,
# so s'_a2_2 is its height above the ground.
#
# Limits (Table 6.6, whose bounds are on b'_a2_3 = sin(phi/2), not on phi) are
# written here as the angles phi and stored by the loader as sin(phi/2).
# Hips and shoulders: Table 6.6 gives sin(-pi/2)..sin(pi/2), i.e. phi in [-pi, pi]: unlimited.
name: biped
version: 1
space: planar
gravity: [0, -9.81]                 # e1 horizontal (walking direction), e2 up

bodies:                             # Table 6.4: m_alpha [kg], I_alpha_3 [kg m^2]
  - {name: torso,      mass: 47.0, inertia: 2.25}    # alpha = 1
  - {name: thigh_r,    mass: 9.0,  inertia: 0.167}   # alpha = 2
  - {name: shank_r,    mass: 5.0,  inertia: 0.09}    # alpha = 3
  - {name: foot_r,     mass: 1.6,  inertia: 0.006}   # alpha = 4
  - {name: thigh_l,    mass: 9.0,  inertia: 0.167}   # alpha = 5
  - {name: shank_l,    mass: 5.0,  inertia: 0.09}    # alpha = 6
  - {name: foot_l,     mass: 1.6,  inertia: 0.006}   # alpha = 7
  - {name: upperarm_1, mass: 2.35, inertia: 0.019}   # alpha = 8
  - {name: forearm_1,  mass: 2.35, inertia: 0.019}   # alpha = 9
  - {name: upperarm_2, mass: 2.35, inertia: 0.019}   # alpha = 10
  - {name: forearm_2,  mass: 2.35, inertia: 0.019}   # alpha = 11

hinges:
  # ---- right leg ---------------------------------------------------------------------------
  - name: hip_r                     # hinge 1
    alpha: thigh_r
    beta: torso
    links:
      - offset: [0, 0.32]           # Table 6.5, hinge 1: s'_11 = 0.32 e2
      - offset: [0, 0.225]          # Table 6.5, hinge 1: s'_12 = 0.225 e2
        rotation: pin               # Table 6.5, hinge 1: b'_12 = b'_12_3 e3
        dof: {name: hip_r}          # Table 6.6, hinge 1: phi in [-pi, pi], i.e. unlimited

  - name: knee_r                    # hinge 2
    alpha: shank_r
    beta: thigh_r
    links:
      - offset: [0, 0.225]          # Table 6.5, hinge 2: s'_21 = 0.225 e2
      - offset: [0, 0.225]          # Table 6.5, hinge 2: s'_22 = 0.225 e2
        rotation: pin               # Table 6.5, hinge 2: b'_22_3 e3
        dof: {name: knee_r, limits: [-pi/72, pi]}   # Table 6.6, hinge 2: sin(-pi/144) <= b' <= sin(pi/2)

  - name: ankle_r                   # hinge 3
    alpha: foot_r
    beta: shank_r
    links:
      - offset: [0, 0.225]          # Table 6.5, hinge 3: s'_31 = 0.225 e2
      - offset: [-0.1, 0]           # Table 6.5, hinge 3: s'_32 = -0.1 e1
        rotation: pin               # Table 6.5, hinge 3: b'_32_3 e3
        dof: {name: ankle_r, limits: [-pi/4, pi]}   # Table 6.6, hinge 3: sin(-pi/8) <= b' <= sin(pi/2)

  - name: ball_r                    # hinge 4: ball of the right foot on the ground
    alpha: ground
    beta: foot_r
    links:
      - offset: [-0.1, 0]           # Table 6.5, hinge 4: s'_41 = -0.1 e1
      - offset: [-0.1, 0]           # Table 6.5, hinge 4: s'_42 = (s'_42_1 - 0.1) e1 + s'_42_2 e2
        rotation: pin               # Table 6.5, hinge 4: b'_42_3 e3; Table 6.7: tau'_42_3 = 0
        slides:
          - axis: [1, 0]            # s'_42_1: tangential
            friction: 0.5           # Table 6.7: f'_42_1 = -mu0 sgn(sdot'_42_1) f'_42_2 when sliding.
                                    # mu0 is not in the tables: 0.5 is our choice.
          - axis: [0, 1]            # s'_42_2: normal
            contact: true           # Table 6.6: s'_min 42_2 = 0, unilateral (the ground)
            limits: [0, ~]

  - name: heel_r                    # hinge 5: heel of the right foot on the ground
    alpha: ground
    beta: foot_r
    links:
      - offset: [0.1, 0]            # Table 6.5, hinge 5: s'_51 = 0.1 e1
      - offset: [-0.1, 0]           # Table 6.5, hinge 5: s'_52 = (s'_52_1 - 0.1) e1 + s'_52_2 e2
        rotation: pin               # Table 6.5, hinge 5: b'_52_3 e3; Table 6.7: tau'_52_3 = 0
        slides:
          - axis: [1, 0]            # s'_52_1: tangential
            friction: 0.5           # Table 6.7 (mu0: our choice, see hinge 4)
          - axis: [0, 1]            # s'_52_2: normal
            contact: true           # Table 6.6: s'_min 52_2 = 0
            limits: [0, ~]

  # ---- left leg: hinges 6-10 as 1-5 (Tables 6.5-6.7 list them together) ------------------------
  - name: hip_l                     # hinge 6
    alpha: thigh_l
    beta: torso
    links:
      - offset: [0, 0.32]           # Table 6.5, hinge 6: s'_61 = 0.32 e2
      - offset: [0, 0.225]          # Table 6.5, hinge 6: s'_62 = 0.225 e2
        rotation: pin
        dof: {name: hip_l}          # Table 6.6, hinge 6: unlimited

  - name: knee_l                    # hinge 7
    alpha: shank_l
    beta: thigh_l
    links:
      - offset: [0, 0.225]          # Table 6.5, hinge 7: s'_71 = 0.225 e2
      - offset: [0, 0.225]          # Table 6.5, hinge 7: s'_72 = 0.225 e2
        rotation: pin
        dof: {name: knee_l, limits: [-pi/72, pi]}   # Table 6.6, hinge 7

  - name: ankle_l                   # hinge 8
    alpha: foot_l
    beta: shank_l
    links:
      - offset: [0, 0.225]          # Table 6.5, hinge 8: s'_81 = 0.225 e2
      - offset: [-0.1, 0]           # Table 6.5, hinge 8: s'_82 = -0.1 e1
        rotation: pin
        dof: {name: ankle_l, limits: [-pi/4, pi]}   # Table 6.6, hinge 8

  - name: ball_l                    # hinge 9: ball of the left foot on the ground
    alpha: ground
    beta: foot_l
    links:
      - offset: [-0.1, 0]           # Table 6.5, hinge 9: s'_91 = -0.1 e1
      - offset: [-0.1, 0]           # Table 6.5, hinge 9: s'_92 = (s'_92_1 - 0.1) e1 + s'_92_2 e2
        rotation: pin               # Table 6.5, hinge 9: b'_92_3 e3; Table 6.7: tau'_92_3 = 0
        slides:
          - axis: [1, 0]            # s'_92_1: tangential
            friction: 0.5           # Table 6.7 (mu0: our choice, see hinge 4)
          - axis: [0, 1]            # s'_92_2: normal
            contact: true           # Table 6.6: s'_min 92_2 = 0
            limits: [0, ~]

  - name: heel_l                    # hinge 10: heel of the left foot on the ground
    alpha: ground
    beta: foot_l
    links:
      - offset: [0.1, 0]            # Table 6.5, hinge 10: s'_101 = 0.1 e1
      - offset: [-0.1, 0]           # Table 6.5, hinge 10: s'_102 = (s'_102_1 - 0.1) e1 + s'_102_2 e2
        rotation: pin               # Table 6.5, hinge 10: b'_102_3 e3; Table 6.7: tau'_102_3 = 0
        slides:
          - axis: [1, 0]            # s'_102_1: tangential
            friction: 0.5           # Table 6.7 (mu0: our choice, see hinge 4)
          - axis: [0, 1]            # s'_102_2: normal
            contact: true           # Table 6.6: s'_min 102_2 = 0
            limits: [0, ~]

  # ---- arms --------------------------------------------------------------------------------
  - name: shoulder_1                # hinge 11
    alpha: upperarm_1
    beta: torso
    links:
      - offset: [0, -0.18]          # Table 6.5, hinge 11: s'_111 = -0.18 e2
      - offset: [0, 0.15]           # Table 6.5, hinge 11: s'_112 = 0.15 e2
        rotation: pin
        dof: {name: shoulder_1}     # Table 6.6, hinge 11: phi in [-pi, pi], unlimited

  - name: elbow_1                   # hinge 12
    alpha: forearm_1
    beta: upperarm_1
    links:
      - offset: [0, 0.15]           # Table 6.5, hinge 12: s'_121 = 0.15 e2
      - offset: [0, 0.15]           # Table 6.5, hinge 12: s'_122 = 0.15 e2
        rotation: pin
        dof: {name: elbow_1, limits: [-pi, 0]}      # Table 6.6, hinge 12: sin(-pi/2) <= b' <= 0

  - name: shoulder_2                # hinge 13
    alpha: upperarm_2
    beta: torso
    links:
      - offset: [0, -0.18]          # Table 6.5, hinge 13
      - offset: [0, 0.15]           # Table 6.5, hinge 13
        rotation: pin
        dof: {name: shoulder_2}     # Table 6.6, hinge 13: unlimited

  - name: elbow_2                   # hinge 14
    alpha: forearm_2
    beta: upperarm_2
    links:
      - offset: [0, 0.15]           # Table 6.5, hinge 14
      - offset: [0, 0.15]           # Table 6.5, hinge 14
        rotation: pin
        dof: {name: elbow_2, limits: [-pi, 0]}      # Table 6.6, hinge 14

actuators:                          # Table 6.7: tau'_a2_3 = u_a (a = 1..3), u_(a-2) (6..8), u_(a-4) (11..14)
  - {name: u1,  dof: hip_r}         # hinge 1
  - {name: u2,  dof: knee_r}        # hinge 2
  - {name: u3,  dof: ankle_r}       # hinge 3
  - {name: u4,  dof: hip_l}         # hinge 6
  - {name: u5,  dof: knee_l}        # hinge 7
  - {name: u6,  dof: ankle_l}       # hinge 8
  - {name: u7,  dof: shoulder_1}    # hinge 11
  - {name: u8,  dof: elbow_1}       # hinge 12
  - {name: u9,  dof: shoulder_2}    # hinge 13
  - {name: u10, dof: elbow_2}       # hinge 14
