# A four-bar mechanism with flexible links in a vertical plane, driven at its crank (SI units).
#
# Ground pivots A = (0, 0) and D = (0.4, 0) in the x-y plane, gravity along -y, all hinge axes
# along z. Crank A-B, 0.1 m, steel bar 20 x 10 mm; coupler B-C, 0.35 m, and rocker D-C, 0.3 m,
# steel strips 20 mm wide (along z) and 3 mm thick (in the plane), so that they bend in the
# plane of motion (coupler: first pinned-pinned bending frequency about 57 Hz). Shortest plus
# longest link 0.1 + 0.4 <= 0.35 + 0.3, the crank the shortest: a Grashof crank-rocker, the
# crank turns fully while the rocker swings. Assembled with the crank along +y, C on the upper
# branch: B = (0, 0.1), C = (0.298721895053173, 0.282387580212692) (|BC| = 0.35, |DC| = 0.3).
# Data: chosen for this example (steel E = 210 GPa, nu = 0.3, rho = 7850 kg/m^3).
#
# Each link is a member of beam elements; each pin is a revolute joint between the end nodes of
# two links (B1-B2, C1-C2) or between a link and the ground (A, D). The loop has flexible
# links, so its joint equations are independent (a loop of rigid bodies with four parallel
# revolute joints would be refused as redundant, docs/joints.md). The crank's joint is driven:
# from rest, its speed rises smoothly to 1 turn per second over 0.5 s,
#   angle = pi (t - (0.5 / pi) sin(pi t / 0.5))  for t < 0.5,   2 pi (t - 0.25) after,
# (speed pi (1 - cos(2 pi t)), continuous with its derivative), then one full turn to t = 1.5.
# The strips' axial modes (up to 2.5e5 rad/s) would hold the explicit integrator to steps of
# 5 us; the implicit one with 1 ms steps (17 per period of the coupler's first bending mode)
# takes 1500 steps, about 0.5 s.
#
# What to expect (tests/examples/examples_test.cpp checks each): the crank joint's q follows its
# drive; the rocker angle (joint D's q) follows the rigid linkage's loop closure to within the
# links' deflection (below a milliradian); the joint equations hold at round-off
# (summary.json: constraint_position, constraint_velocity); the ground joints' reactions carry
# the weight of the links (over the turn, their mean less the weight is the change of momentum
# divided by the time); energy.csv's total only decreases, by the implicit
# integrator's damping of the unresolved modes, a small fraction of the drive's work.
title: flexible four-bar mechanism driven at its crank
analysis:
  type: dynamic
  t_end: 1.5
  integrator: esdirk
  step: 1.0e-3
gravity: [0, -9.81, 0]
sections:
  - id: crank
    material: {E: 2.1e11, nu: 0.3, rho: 7850}
    shape: {rectangle: {width: 0.02, height: 0.01}}   # width along z (section axis 2)
  - id: strip
    material: {E: 2.1e11, nu: 0.3, rho: 7850}
    shape: {rectangle: {width: 0.02, height: 0.003}}
nodes:
  - {id: A, position: [0, 0, 0]}
  - {id: B1, position: [0, 0.1, 0]}
  - {id: B2, position: [0, 0.1, 0]}
  - {id: C1, position: [0.298721895053173, 0.282387580212692, 0]}
  - {id: C2, position: [0.298721895053173, 0.282387580212692, 0]}
  - {id: D, position: [0.4, 0, 0]}
members:
  - {id: crank, section: crank, from: A, to: B1, elements: 2, e2: [0, 0, 1]}
  - {id: coupler, section: strip, from: B2, to: C1, elements: 4, e2: [0, 0, 1]}
  - {id: rocker, section: strip, from: D, to: C2, elements: 4, e2: [0, 0, 1]}
joints:
  - id: A
    type: revolute
    nodes: [A, ground]
    axis: [0, 0, 1]
    drive: "t < 0.5 ? pi * (t - 0.5 / pi * sin(pi * t / 0.5)) : 2 * pi * (t - 0.25)"
  - {id: B, type: revolute, nodes: [B1, B2], axis: [0, 0, 1]}
  - {id: C, type: revolute, nodes: [C1, C2], axis: [0, 0, 1]}
  - {id: D, type: revolute, nodes: [D, ground], axis: [0, 0, 1]}
output: {every: 0.0025, vtk: false}
