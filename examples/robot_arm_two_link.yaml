# A two-link flexible robot arm whose shoulder and elbow joints follow drive functions: a
# rest-to-rest move in a horizontal plane, then the residual vibration (SI units).
#
# The shoulder is a revolute joint about z between the first link's root and the ground at the
# origin; the elbow a revolute joint about z between the two links at (0.5, 0, 0). Link 1:
# 0.5 m, link 2: 0.4 m, aluminium strips (E = 70 GPa, nu = 0.33, rho = 2700 kg/m^3) 40 mm tall
# (along z) and 5 and 4 mm thick in the plane of motion, five and four elements: flexible in the
# plane (in-plane EI 29.2 and 14.9 N m^2), stiff out of it. The elbow motor, 1 kg with
# principal moments 1e-3 kg m^2, sits on link 1's end; a payload of 0.5 kg at the tip.
# Gravity is left out: it would act along z, normal to the plane of motion, and only add the
# links' sag. Data: chosen for this example (a laboratory flexible arm).
#
# Both joints follow the cycloidal rest-to-rest profile over T = 1 s, which starts and ends
# with zero speed and zero acceleration:
#   q(t) = Q (t / T - sin(2 pi t / T) / (2 pi))  for t < T,   Q after,
# shoulder Q = pi/2 (the arm turns from along +x to along +y), elbow Q = pi/2 relative to link 1
# (q counts link 2's rotation relative to link 1), so that the rigid arm would end with its
# tip at (-0.4, 0.5, 0). The flexible links lag behind during the move and the arm keeps
# vibrating about that position after it (first in-plane mode near 2.5 Hz). The implicit
# integrator with 1 ms steps resolves that vibration (hundreds of steps per period) and damps
# the links' axial modes; 3000 steps, about 0.5 s.
#
# What to expect (tests/examples/examples_test.cpp checks each): both joints' q follow their
# drives to round-off; the tip vibrates about the rigid arm's final position after the move;
# once the joints stop the drives do no more work (energy.csv: external_work constant) and the
# vibration keeps its energy (kinetic + strain constant: nothing dissipates); the joint
# equations hold at round-off (summary.json).
title: two-link flexible robot arm, rest-to-rest move
analysis:
  type: dynamic
  t_end: 3
  integrator: esdirk
  step: 1.0e-3
sections:
  - id: link1
    material: {E: 7.0e10, nu: 0.33, rho: 2700}
    shape: {rectangle: {width: 0.04, height: 0.005}}   # width along z (section axis 2)
  - id: link2
    material: {E: 7.0e10, nu: 0.33, rho: 2700}
    shape: {rectangle: {width: 0.04, height: 0.004}}
nodes:
  - {id: shoulder, position: [0, 0, 0]}
  - {id: elbow1, position: [0.5, 0, 0], mass: 1.0, inertia: [1.0e-3, 1.0e-3, 1.0e-3]}
  - {id: elbow2, position: [0.5, 0, 0]}
  - {id: tip, position: [0.9, 0, 0], mass: 0.5}
members:
  - {id: link1, section: link1, from: shoulder, to: elbow1, elements: 5, e2: [0, 0, 1]}
  - {id: link2, section: link2, from: elbow2, to: tip, elements: 4, e2: [0, 0, 1]}
joints:
  - id: shoulder
    type: revolute
    nodes: [shoulder, ground]
    axis: [0, 0, 1]
    drive: "t < 1 ? pi / 2 * (t - sin(2 * pi * t) / (2 * pi)) : pi / 2"
  - id: elbow
    type: revolute
    nodes: [elbow2, elbow1]
    axis: [0, 0, 1]
    drive: "t < 1 ? pi / 2 * (t - sin(2 * pi * t) / (2 * pi)) : pi / 2"
output: {every: 0.0025, vtk: false}
