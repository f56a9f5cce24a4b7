# The paper's Example 1: a cantilever 45-degree bend with an out-of-plane tip load.
#
# A circular arc of radius 100 spanning 45 degrees in the x-z plane, clamped at the origin,
# nine equal straight elements, a dead load P along y at the free end (as the paper states it;
# Bathe and Bolourchi 1979 and REFERENCE.md use the same problem turned). Square 1 x 1 section,
# E = 1e7, G = 5e6: EA = 1e7, GA = G A = 5e6 (the paper's eq 18 has no shear factor),
# GJ = G * 0.1406 = 7.03e5 (torsion constant of the unit square), EI = E / 12 = 8.3333e5.
# Load parameter k = P R^2 / EI: six steps up to P = 600 (k = 7.2), the range of the paper's Fig. 3.
#
# Expected tip position at P = 600 (verification: docs/verification.md):
#   Bathe and Bolourchi 1979:   (15.9, 53.4, 47.2) in this frame (x, y, z)
#   flexdyn, 9 elements:        printed by `flexdyn run examples/bend45.yaml`
title: 45-degree bend, tip load 600 (paper Example 1)

analysis:
  type: static
  steps: 6
  solver: newton

sections:
  - id: square
    EA: 1.0e7
    GA2: 5.0e6
    GA3: 5.0e6
    GJ: 7.03e5
    EI2: 833333.3333333334
    EI3: 833333.3333333334

nodes:
  - id: root
    position: [0, 0, 0]
  - id: tip
    position: [29.289321881345245, 0, 70.71067811865476]   # 100 (1 - cos 45), 0, 100 sin 45

members:
  - id: bend
    section: square
    from: root
    to: tip
    elements: 9
    arc: {center: [100, 0, 0]}

supports:
  - node: root
    fix: all

loads:
  - node: tip
    force: [0, 600, 0]

output:
  vtk: false
