# Benchmark problem 2 of Bauchau, Betsch, Cardona, Gerstmayr, Jonker, Masarati, Sonneville,
# "Validation of flexible multibody dynamics beam formulations using benchmark problems",
# Multibody Syst Dyn 37 (2016) 29-48: the flexible four-bar mechanism with a misaligned joint.
# Data: ../shared/reference/REFERENCE.md 7, as the public input decks of the comparison give
# it (SI units). Results beside the definition's: docs/joint_benchmarks.md.
#
# As defined:
# - points A (0, 0, 0), B (0, 0.12, 0), C (0.24, 0.12, 0), D (0.24, 0, 0); bar 1 A-B (crank),
#   bar 2 B-C (coupler), bar 3 C-D (follower);
# - steel bars, the section values of the decks (bars 1 and 2: 16 x 16 mm; bar 3: 8 x 8 mm);
# - revolute joints: A to the ground, axis z, driven; B between bars 1 and 2, axis z; D to the
#   ground, axis z; C between bars 2 and 3, axis tilted by 5 degrees out of the normal towards
#   bar 3: (0, -sin 5 deg, cos 5 deg);
# - crank angle -0.6 t about +z (B first moves towards +x); no gravity; 12 s.
# Choices the definition leaves open, made here:
# - five equal elements per bar (an odd number: the middle of bar 1, where the benchmark
#   compares sectional forces, is the Gauss point of element bar1:3 in elements.csv);
# - each joint between two distinct nodes at the same point (B1-B2, C2-C3), the first node of
#   each joint the one listed first below: joint D's q is bar 3's rotation about z relative to
#   the ground, joint A's the crank's;
# - e2 along z for every bar (any choice: the sections are square, EI2 = EI3, GA2 = GA3);
# - the mechanism starts undeformed at t = 0, and the drive -0.6 t sets the crank turning at
#   -0.6 rad/s at once (the definition's drive has no start-up ramp), so the bars' bending
#   modes are excited from the start;
# - the implicit integrator with fixed steps of 0.25 ms: about 13 per period of the bars'
#   out-of-plane vibration (near 300 Hz) that the drive's sudden start excites (the bars'
#   axial modes, up to 5e5 rad/s, would hold the explicit integrator to steps of a few
#   microseconds). With 1 ms steps (60 s) that vibration is filtered out: point C stays
#   within 1.1e-4 m of this run, the forces at the middle of bar 1 along the bar and in the
#   plane (N1, N2, M1, M3) within 0.5 to 2 % of their peaks (root mean square over the run;
#   up to 7 % near the change points), but N3 and M2 lose their vibration;
# - output every 10 ms.
# Run time: 48 000 steps, about 11 s of one core.
# What happens: the parallelogram reaches its change point (all joints in line) at
# t = 2.618 s; there the flexible mechanism takes the crossed branch (the follower turns back
# while the crank goes on), and at the second change point, t = 7.854 s, returns to the
# parallelogram branch: joints.csv, joint D's q. The misaligned joint C forces the bars out of
# their plane: point C moves along z and bar 1 carries torque and out-of-plane bending.
title: Bauchau et al. (2016) problem 2, flexible four-bar mechanism with a misaligned joint
analysis:
  type: dynamic
  t_end: 12
  integrator: esdirk
  step: 2.5e-4
sections:
  - {id: bars12, EA: 5.29920e7, GA2: 1.68803e7, GA3: 1.68803e7, GJ: 7.33488e2,
     EI2: 1.13050e3, EI3: 1.13050e3, rhoA: 1.99680, rhoJ: 8.51968e-5,
     rhoI2: 4.25984e-5, rhoI3: 4.25984e-5}
  - {id: bar3, EA: 1.32480e7, GA2: 4.22008e6, GA3: 4.22008e6, GJ: 4.58430e1,
     EI2: 7.06560e1, EI3: 7.06560e1, rhoA: 0.49920, rhoJ: 5.32480e-6,
     rhoI2: 2.66240e-6, rhoI3: 2.66240e-6}
nodes:
  - {id: A, position: [0, 0, 0]}
  - {id: B1, position: [0, 0.12, 0]}
  - {id: B2, position: [0, 0.12, 0]}
  - {id: C2, position: [0.24, 0.12, 0]}
  - {id: C3, position: [0.24, 0.12, 0]}
  - {id: D, position: [0.24, 0, 0]}
members:
  - {id: bar1, section: bars12, from: A, to: B1, elements: 5, e2: [0, 0, 1]}
  - {id: bar2, section: bars12, from: B2, to: C2, elements: 5, e2: [0, 0, 1]}
  - {id: bar3, section: bar3, from: C3, to: D, elements: 5, e2: [0, 0, 1]}
joints:
  - {id: A, type: revolute, nodes: [A, ground], axis: [0, 0, 1], drive: "-0.6 * t"}
  - {id: B, type: revolute, nodes: [B1, B2], axis: [0, 0, 1]}
  # (0, -sin 5 deg, cos 5 deg)
  - {id: C, type: revolute, nodes: [C2, C3], axis: [0, -0.0871557427476582, 0.996194698091746]}
  - {id: D, type: revolute, nodes: [D, ground], axis: [0, 0, 1]}
output: {every: 0.01, vtk: false}
