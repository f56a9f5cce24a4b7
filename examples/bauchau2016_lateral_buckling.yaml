# Benchmark problem 3 of Bauchau, Betsch, Cardona, Gerstmayr, Jonker, Masarati, Sonneville,
# "Validation of flexible multibody dynamics beam formulations using benchmark problems",
# Multibody Syst Dyn 37 (2016) 29-48: lateral buckling of a thin strip pushed in its stiff plane
# by a crank and a link. Data: ../shared/reference/REFERENCE.md 8, as the public input decks of
# the comparison give it (SI units). Results beside the definition's: docs/joint_benchmarks.md.
#
# As defined:
# - beam: L = 1 along x, clamped at x = 0, tip T = (1, 0, 0); stiff (loading) plane x-z,
#   lateral (weak) direction y;
# - the joint point C = T + (0, d, 0), d = 0.1 mm: a lateral imperfection, a rigid offset
#   carried by the tip;
# - spherical joint at C between the beam tip and the top of a link running straight down
#   (-z), l = 0.25, to B = (1, d, -0.25); revolute joint at B, axis y, between the link and a
#   crank running towards -x, c = 0.05, to the ground pivot G = (0.95, d, -0.25); revolute
#   joint to the ground at G, axis y, driven: phi(t) = (pi/2)(1 - cos(pi t / T)) for t <= T,
#   then pi, T = 0.4 s, the crank tip B first moving up (+z);
# - sections of the table (beam, link, crank), polar rotary inertia the sum of the two;
# - no gravity; 0.8 s.
# Choices the definition leaves open, made here:
# - section axes: e2 = y for all three bodies, so axis 2 is y and axis 3 the third direction
#   (z for the beam): beam EI2 = EI_y = 60830 (stiff plane), EI3 = EI_z = 608.3 (lateral),
#   GA2 = GA_y, GA3 = GA_z, rhoI2 = rhoI_y, rhoI3 = rhoI_z, rhoJ = rhoI_y + rhoI_z (the link and
#   the crank are isotropic: the choice does not matter for them);
# - meshes: beam 20 elements (mid-span x = 0.5 is node beam/10; its sectional forces are the
#   mean of the Gauss points of beam:10 and beam:11 at x = 0.475 and 0.525), link 4, crank 1;
#   with 10 beam elements the buckle starts at the same time and its first peak of the lateral
#   mid-span displacement (t = 0.18 s) is 4 % smaller;
# - the offset d: the tip node stays at T; the spherical joint's point `at` C is attached to the
#   tip node rigidly (a joint point moves with its node, MODEL_FORMAT.md) and the link's top
#   node is at C;
# - the drive about +y: phi about -y, written as -phi(t) about the axis [0, 1, 0] (a positive
#   rotation about +y would move B down);
# - joint C's first node is the beam tip, so joints.csv gives the force on the beam's tip
#   (the link force on the beam);
# - the explicit integrator (verner, rtol 1e-6): it keeps the energy to its tolerance, and the
#   stiffest element (the crank, 0.05 m) holds the step to about 4 microseconds;
# - the model starts undeformed and at rest; output every 2 ms.
# Run time: about 135 000 steps, 18 s.
# What happens: while the crank lifts the tip (to 5 cm at t = 0.2 s) the link force passes the
# classical critical load of the cantilever, 4.013 sqrt(EI_z GJ) / L^2 = 2.93 kN
# (REFERENCE.md 8), the strip buckles sideways (mid-span lateral displacement and twist grow
# from the imperfection's scale to centimetres within a few hundredths of a second) and keeps
# swinging sideways while the crank finishes its half turn and stops.
title: Bauchau et al. (2016) problem 3, lateral buckling of a strip pushed by a crank and link
analysis:
  type: dynamic
  t_end: 0.8
  rtol: 1.0e-6
sections:
  - {id: beam, EA: 73.0e6, GA2: 5.025e6, GA3: 23.40e6, GJ: 877.2, EI2: 60830, EI3: 608.3,
     rhoA: 2.68, rhoJ: 2255.33e-6, rhoI2: 2233e-6, rhoI3: 22.33e-6}
  - {id: link, EA: 33.02e6, GA2: 10.81e6, GA3: 10.81e6, GJ: 914.5, EI2: 1189, EI3: 1189,
     rhoA: 1.212, rhoJ: 87.3e-6, rhoI2: 43.65e-6, rhoI3: 43.65e-6}
  - {id: crank, EA: 132.1e6, GA2: 43.22e6, GA3: 43.22e6, GJ: 14630, EI2: 19020, EI3: 19020,
     rhoA: 4.85, rhoJ: 1396.6e-6, rhoI2: 698.3e-6, rhoI3: 698.3e-6}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0]}
  - {id: link_top, position: [1, 0.0001, 0]}
  - {id: link_bottom, position: [1, 0.0001, -0.25]}
  - {id: crank_tip, position: [1, 0.0001, -0.25]}
  - {id: pivot, position: [0.95, 0.0001, -0.25]}
members:
  - {id: beam, section: beam, from: root, to: tip, elements: 20, e2: [0, 1, 0]}
  - {id: link, section: link, from: link_top, to: link_bottom, elements: 4, e2: [0, 1, 0]}
  - {id: crank, section: crank, from: pivot, to: crank_tip, elements: 1, e2: [0, 1, 0]}
supports:
  - {node: root, fix: all}
joints:
  - {id: C, type: spherical, nodes: [tip, link_top], at: [1, 0.0001, 0]}
  - {id: B, type: revolute, nodes: [link_bottom, crank_tip], axis: [0, 1, 0]}
  - id: G
    type: revolute
    nodes: [pivot, ground]
    axis: [0, 1, 0]
    drive: "t <= 0.4 ? -(pi / 2) * (1 - cos(pi * t / 0.4)) : -pi"
output: {every: 0.002, vtk: false}
