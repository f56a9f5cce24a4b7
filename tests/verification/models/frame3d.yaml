# A 3D frame for the equilibrium check (tests/verification/reactions_test.cpp): a column and a
# beam meeting at an angle, clamped at the column's foot and held by a ball joint (translations)
# at the beam's far end. Loads at the corner, at interior nodes of both members, moments and a
# follower load, large enough for a large 3D deflection (the lever arms of the applied forces
# move). The sum of reactions and loads, and of their moments about the origin, must vanish at
# every load step.
title: 3D frame, two members at an angle, two supports

analysis:
  type: static
  steps: 4

sections:
  - id: tube
    EA: 1.0e5
    GA2: 4.0e4
    GA3: 4.0e4
    GJ: 80.0
    EI2: 100.0
    EI3: 60.0

nodes:
  - id: foot
    position: [0, 0, 0]
  - id: corner
    position: [0, 0, 4]
  - id: end
    position: [3, 2, 5]

members:
  - id: column
    section: tube
    from: foot
    to: corner
    elements: 8
    e2: [1, 0, 0]
  - id: beam
    section: tube
    from: corner
    to: end
    elements: 8
    e2: [0, 0, 1]

supports:
  - node: foot
    fix: all
  - node: end
    fix: translations

loads:
  - node: corner
    force: [6, -4, -3]
  - node: column/4
    force: [0, 5, 0]
  - node: beam/5
    force: [-2, 1, -8]
    moment: [3, -2, 4]
  - node: beam/2                # a follower load: components in the node's current axes
    force: [1, 2, -1]
    moment: [0, 2, 1]
    frame: node

output:
  vtk: false
