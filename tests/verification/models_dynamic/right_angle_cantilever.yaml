# Right-angle cantilever under an out-of-plane pulse (Simo & Vu-Quoc 1988, CMAME 66; data as
# in ../shared/reference/REFERENCE.md section 6, grade C). Two legs of length 10 in the x-y
# plane, clamped at `root`, free at `tip`; a force along z at the elbow, 50 t for t <= 1,
# 50 (2 - t) for 1 <= t <= 2, zero afterwards. EA = GA = 1e6, GJ = EI = 1e3, rhoA = 1,
# rotary inertia per unit length diag(20, 10, 10) (polar, bending, bending).
# Expected (tests/verification/dynamics_right_angle_test.cpp): out-of-plane displacement uz of
# the tip: first maximum +8.29 near t = 7.7, first minimum -9.67 near t = 16.0; of the elbow:
# +5.50 near t = 3.05, -3.87 near t = 10.8 (digitised, about +-0.5 and +-1 s).
title: right-angle cantilever, out-of-plane pulse (Simo & Vu-Quoc 1988)
analysis: {type: dynamic, t_end: 30.0, rtol: 1.0e-6, atol: 1.0e-8}
sections:
  - {id: frame, EA: 1.0e6, GA2: 1.0e6, GA3: 1.0e6, GJ: 1.0e3, EI2: 1.0e3, EI3: 1.0e3,
     rhoA: 1.0, rhoJ: 20.0, rhoI2: 10.0, rhoI3: 10.0}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: elbow, position: [0, 10, 0]}
  - {id: tip, position: [-10, 10, 0]}
members:
  - {id: leg1, section: frame, from: root, to: elbow, elements: 10, e2: [0, 0, 1]}
  - {id: leg2, section: frame, from: elbow, to: tip, elements: 10, e2: [0, 0, 1]}
supports:
  - {node: root, fix: all}
loads:
  - {node: elbow, force: [0, 0, 50], scale: "t < 1 ? t : (t < 2 ? 2 - t : 0)"}
output: {every: 0.02, nodes: [elbow, tip], elements: none, vtk: false}
