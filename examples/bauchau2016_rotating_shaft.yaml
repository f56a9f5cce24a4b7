# Benchmark problem 4 of Bauchau, Betsch, Cardona, Gerstmayr, Jonker, Masarati, Sonneville,
# "Validation of flexible multibody dynamics beam formulations using benchmark problems",
# Multibody Syst Dyn 37 (2016) 29-48: run-up of a rotating shaft with an offset disk through its
# first critical speed. Data: ../shared/reference/REFERENCE.md 9, as the public input decks of
# the comparison give it (SI units). Results beside the definition's: docs/joint_benchmarks.md.
#
# As defined:
# - hollow steel tube along x, L = 6 m, radii 50 and 45 mm: EA 313.4e6, GA 60.5e6 (both), GJ
#   272.7e3, EI 354.5e3 (both), rhoA 11.64, rhoI 13.17e-3 (both bending axes), polar
#   2 x 13.17e-3;
# - a rigid disk at mid-span, rigidly attached: mass 70.573 kg, spin inertia 2.0325 kg m^2,
#   diametral 1.0310 kg m^2, its centre of mass offset e = 0.05 m from the shaft axis, opposite
#   to gravity;
# - x = 0: translations and both transverse rotations held, spin about x driven (a revolute
#   joint about x to the ground with a drive); x = L: a cylindrical joint along x to the
#   ground (axial translation and spin free, transverse translations and rotations held);
# - gravity 9.81 perpendicular to the axis; spin rate 48 (1 - cos(pi t / 0.5)) / 2 for
#   t <= 0.5, 48 until t = 1, 48 + 12 (1 - cos(pi (t - 1) / 0.25)) up to 72 at t = 1.25, 72
#   after; end 2.5 s.
# Choices the definition leaves open, made here:
# - gravity along -z, the disk's centre of mass at (3, 0, 0.05) at t = 0;
# - the disk: a node at its centre of mass with its mass and principal moments about the node
#   axes (x the spin axis), welded to the shaft's mid-span node by a `rigid` joint;
# - the drive is the spin angle, the rate integrated in closed form:
#     24 (t - (0.5 / pi) sin(2 pi t))                          t <= 0.5
#     12 + 48 (t - 0.5)                                        t <= 1
#     36 + 60 (t - 1) - (3 / pi) sin(4 pi (t - 1))             t <= 1.25
#     51 + 72 (t - 1.25)                                       after;
# - the shaft: 12 equal elements, e2 along y; mid-span is the node `mid`, the elements beside
#   it are shaft1:6 and shaft2:1 (Gauss points 0.25 m on either side: the shear force jumps
#   across the disk, the bending moment at mid-span is taken as their mean);
# - the shaft starts straight and at rest with gravity acting from t = 0 (the definition
#   gives no initial sag), so the shaft also swings about its static deflection;
# - the explicit integrator (verner, rtol 1e-6): about 56 000 steps;
# - output every 2.5 ms (about 35 outputs per turn at 72 rad/s).
# Run time: about 7 s.
# What happens: the unbalance whirls the mid-span about the sagged axis at the spin rate. At
# 48 rad/s, below the first critical speed (the first bending mode, 57.6 rad/s), the whirl
# radius stays below 0.14 m; on the run-up to 72 rad/s the shaft passes its critical speed and
# the whirl grows to 0.29 m, then beats between 0.1 and 0.29 m (no damping in the definition).
title: Bauchau et al. (2016) problem 4, run-up of a rotating shaft through its critical speed
analysis:
  type: dynamic
  t_end: 2.5
  rtol: 1.0e-6
gravity: [0, 0, -9.81]
sections:
  - {id: tube, EA: 313.4e6, GA2: 60.5e6, GA3: 60.5e6, GJ: 272.7e3, EI2: 354.5e3, EI3: 354.5e3,
     rhoA: 11.64, rhoJ: 26.34e-3, rhoI2: 13.17e-3, rhoI3: 13.17e-3}
nodes:
  - {id: left, position: [0, 0, 0]}
  - {id: mid, position: [3, 0, 0]}
  - {id: right, position: [6, 0, 0]}
  - {id: disk, position: [3, 0, 0.05], mass: 70.573, inertia: [2.0325, 1.0310, 1.0310]}
members:
  - {id: shaft1, section: tube, from: left, to: mid, elements: 6, e2: [0, 1, 0]}
  - {id: shaft2, section: tube, from: mid, to: right, elements: 6, e2: [0, 1, 0]}
joints:
  - id: spin
    type: revolute
    nodes: [left, ground]
    axis: [1, 0, 0]
    drive: >-
      t <= 0.5 ? 24 * (t - 0.5 / pi * sin(2 * pi * t)) :
      (t <= 1 ? 12 + 48 * (t - 0.5) :
      (t <= 1.25 ? 36 + 60 * (t - 1) - 3 / pi * sin(4 * pi * (t - 1)) : 51 + 72 * (t - 1.25)))
  - {id: bearing, type: cylindrical, nodes: [right, ground], axis: [1, 0, 0]}
  - {id: disk, type: rigid, nodes: [disk, mid]}
output: {every: 0.0025, vtk: false}
