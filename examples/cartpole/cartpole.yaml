# Cart-pole system, the first benchmark of the thesis (section 6.1.1, Figs. 5.1, 5.2, 6.1).
# Format: docs/model-format.md.
#
#   body 1 (cart) slides along e1 on the ground (hinge 1),
#   body 2 (pole) turns about e3 at the cart (hinge 2); the pole is a point mass at its tip,
#   1 m from the pivot. With phi'_22_3 = 0 the tip lies 1 m along +e1 of the cart frame.
name: cartpole
version: 1
space: planar
gravity: [0, -9.81]                # e1 horizontal, e2 up (docs/notation.md, "Units and gravity")

bodies:
  - name: cart                     # Table 6.1, alpha = 1
    mass: 1                        # m_1 = 1 kg
    inertia: 0                     # I_1_3 "—": the cart never rotates, so its inertia is irrelevant
  - name: pole                     # Table 6.1, alpha = 2
    mass: 0.1                      # m_2 = 0.1 kg
    inertia: 0                     # I_2_3 = 0: point mass at the tip of the pole

hinges:
  # (6.1) {S'_1 | s'_1} = {1 | s'_11 e1}: one link, a slide along e1 (frame of the ground).
  - name: track
    alpha: ground                  # c = +1: the link chain starts at the ground
    beta: cart                     # c = -1: ... and ends at the cart
    links:
      - slides:                    # link 1 = {1 | s'_11_1 e1}
          - axis: [1, 0]
            name: x                # s'_11_1, the cart position (sensor signal, section 6.1.1)
            limits: [-5, 5]        # (6.3) s'_11 in [-5, 5] m: the end stops of the track

  # (6.2) {S'_2 | s'_2} = {a'_22 + i b'_22 e3 | 0} {1 | 1 e1}: link 1 = {1 | 1 e1}, link 2 = pin.
  - name: pivot
    alpha: cart
    beta: pole
    links:
      - offset: [1, 0]             # link 1 = {1 | 1 e1}: the pole's tip (its centre of mass) is 1 m from the pivot
      - rotation: pin              # link 2 = {a'_22 + i b'_22 e3 | 0}
        axis: [0, 0, 1]
        dof:
          name: phi                # phi'_22_3, the pole angle (sensor signal); (6.5): ideal, no passive torque

actuators:
  - name: u1                       # (6.4) f'_11_1 = u_1: horizontal force on the cart
    dof: x
    limits: [-20, 20]              # section 6.1.3: actuator force limit u in [-20 N, 20 N]
