# Test model: the pendulum of pendulum_stop.yaml with the pin's limits [-pi, 0] (as Table 6.6's
# elbows, sin(-pi/2) <= b' <= 0): the lower stop is at the upright phi = -pi, where b' = sin(phi/2)
# has its minimum -1.
name: pendulum_stop_pi
space: planar
bodies:
  - {name: rod, mass: 1.0, inertia: 1/12}
hinges:
  - name: pivot
    alpha: ground
    beta: rod
    links:
      - offset: [0, -0.5]
      - rotation: pin
        dof: {name: phi, limits: [-pi, 0]}
