title: lateral-torsional buckling of a deep cantilever under a tip load at the centroid
# Steel rectangle 10 mm wide (section axis 2, global y) and 200 mm high (axis 3, global z),
# L = 2 m, clamped at x = 0, a unit dead load along -z at the tip's centroid: strong-axis bending
# that buckles sideways (y) and twists. EI2 / EI3 = (h / b)^2 = 400: deep enough for the
# classical P_cr = 4.0126 sqrt(EI3 GJ) / L^2 (Prandtl 1899, Michell 1899; Timoshenko & Gere,
# Theory of Elastic Stability, 1961, ch. 6), which neglects the in-plane deflection before
# buckling. tests/verification/modal_buckling_test.cpp changes the mesh and the method.
analysis: {type: buckling, modes: 2, method: linear}
sections:
  - id: deep
    material: {E: 2.1e11, nu: 0.3, rho: 7850}
    shape: {rectangle: {width: 0.01, height: 0.2}}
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
