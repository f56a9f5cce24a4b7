# A satellite boom of three beam segments unfolding from its stowed position about revolute
# hinges with torsion springs and dampers (SI units, no gravity: the satellite flies freely).
#
# The bus is a rigid body (node `bus`, 100 kg, principal moments 16.7 kg m^2, those of a
# 1 m cube) at the origin, not held by anything. The boom's root hinge is on the bus face at
# H0 = (0.5, 0, 0); three segments of 1 m, carbon-fibre tubes (E = 100 GPa, nu = 0.3,
# rho = 1600 kg/m^3, radii 20 and 19 mm: EI = 2331 N m^2, 0.196 kg/m), three elements each,
# stowed in a Z-fold in the x-y plane beside the bus: segment 1 along +y, segment 2 folded back
# by 170 degrees, segment 3 by 170 degrees the other way, so that the segments lie 10 degrees
# apart. Hinge hardware 0.05 kg on each side of each hinge, an instrument of 0.2 kg at the tip.
# Data: chosen for this example (a boom of the class of small-satellite magnetometer booms).
#
# Each hinge is a revolute joint about z with a torsion spring, preloaded at the stowed
# position: its rest angle is the deployed (straight) configuration, -90 degrees at the root
# (nodes [h0, bus]), +170 and -170 degrees at the two fold hinges (q counts the outer segment's
# rotation relative to the inner one). Stiffness 10 N m/rad at the root, 5 at the folds, and
# viscous dampers (6 and 2 N m s/rad) that make the unfolding settle instead of swinging for
# ever. The implicit integrator with steps of 5 ms: the hinge motions take seconds, the boom's
# axial modes (up to 5e4 rad/s) are damped; 3000 steps, about 0.5 s.
#
# What to expect (tests/examples/examples_test.cpp checks each): the boom swings open in about
# 2 s and settles on the springs' rest angles (joints.csv, q), straight along the bus's
# turned x axis; the bus turns the other way (by about 8 degrees about z), so that the centre of
# mass stays where it was and the angular momentum stays zero (no external force or moment);
# energy.csv's total stays at the springs' initial energy (56.35 J) while the dampers' work
# (negative external work) absorbs it; the joint equations hold at round-off (summary.json).
title: three-segment boom deploying from a free-flying satellite
analysis:
  type: dynamic
  t_end: 15
  integrator: esdirk
  step: 0.005
sections:
  - id: cfrp
    material: {E: 1.0e11, nu: 0.3, rho: 1600}
    shape: {tube: {outer_radius: 0.02, inner_radius: 0.019}}
nodes:
  - {id: bus, position: [0, 0, 0], mass: 100, inertia: [16.7, 16.7, 16.7]}
  - {id: h0, position: [0.5, 0, 0], mass: 0.05}
  - {id: h1a, position: [0.5, 1, 0], mass: 0.05}
  - {id: h1b, position: [0.5, 1, 0], mass: 0.05}
  - {id: h2a, position: [0.673648177666931, 0.015192246987792, 0], mass: 0.05}   # + (cos -80, sin -80)
  - {id: h2b, position: [0.673648177666931, 0.015192246987792, 0], mass: 0.05}
  - {id: tip, position: [0.673648177666931, 1.015192246987792, 0], mass: 0.2}
members:
  - {id: seg1, section: cfrp, from: h0, to: h1a, elements: 3, e2: [0, 0, 1]}
  - {id: seg2, section: cfrp, from: h1b, to: h2a, elements: 3, e2: [0, 0, 1]}
  - {id: seg3, section: cfrp, from: h2b, to: tip, elements: 3, e2: [0, 0, 1]}
joints:
  - id: root
    type: revolute
    nodes: [h0, bus]
    axis: [0, 0, 1]
    spring: {stiffness: 10, damping: 6, rest: -1.5707963267948966}    # -90 degrees
  - id: fold1
    type: revolute
    nodes: [h1b, h1a]
    axis: [0, 0, 1]
    spring: {stiffness: 5, damping: 2, rest: 2.9670597283903604}      # +170 degrees
  - id: fold2
    type: revolute
    nodes: [h2b, h2a]
    axis: [0, 0, 1]
    spring: {stiffness: 5, damping: 2, rest: -2.9670597283903604}     # -170 degrees
output: {every: 0.05, vtk: false}
