title: cantilever of aspect h / b = 5 under a tip load, linearized buckling
# The deep cantilever of ltb_deep_cantilever.yaml, 40 mm wide instead of 10 (h / b = 5,
# EI2 / EI3 = 25). Under the transverse tip load it buckles laterally; it has no in-plane
# buckling load. A linear buckling with the initial-displacement terms in K1 once reported an
# in-plane factor (tip uz and ry, no uy) below the lateral one: see
# tests/verification/modal_buckling_test.cpp,
# ModalBuckling.LinearBucklingFindsNoInPlaneRootUnderATransverseLoad. method: nonlinear finds
# the lateral mode 1.06 times higher: the in-plane deflection before buckling raises it.
analysis: {type: buckling, modes: 4, method: linear}
sections:
  - id: deep
    material: {E: 2.1e11, nu: 0.3, rho: 7850}
    shape: {rectangle: {width: 0.04, height: 0.2}}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [2, 0, 0]}
members:
  - {id: beam, section: deep, from: root, to: tip, elements: 20, e2: [0, 1, 0]}
supports:
  - {node: root, fix: all}
loads:
  - {node: tip, force: [0, 0, -1]}
output: {vtk: false}
