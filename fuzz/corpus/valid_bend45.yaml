# The 45-degree bend of Bathe and Bolourchi (1979), as in the paper: arc of radius 100 in the
# x-z plane, clamped at the root, 8 elements, dead tip load 600 along y.
title: 45-degree bend (Bathe and Bolourchi 1979)
analysis:
  type: static
  steps: 10
sections:
  - id: square
    EA: 1.0e7
    GA2: 5.0e6
    GA3: 5.0e6
    GJ: 7.03e5
    EI2: 8.3333e5
    EI3: 8.3333e5
nodes:
  - id: root
    position: [0, 0, 0]
  - id: tip
    position: [29.289321881345245, 0, 70.71067811865474]  # [100 - 100 cos 45, 0, 100 sin 45]
members:
  - id: bend
    section: square
    from: root
    to: tip
    elements: 8
    arc: {center: [100, 0, 0]}
supports:
  - node: root
    fix: all
loads:
  - node: tip
    force: [0, 600, 0]
