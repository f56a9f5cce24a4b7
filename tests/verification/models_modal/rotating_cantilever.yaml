title: uniform cantilever rotating about an axis through its root, perpendicular to it
# The beam along x from the spin centre (clamped root at the origin), spinning about z:
# flapwise bending (u_z, out of the plane of rotation) stiffened by the centrifugal tension,
# chordwise bending (u_y, in the plane) stiffened and softened by the centrifugal force.
# L = EI = rhoA = 1, so that the spin rate is the nondimensional speed
# lambda = Omega sqrt(rhoA L^4 / EI) of Wright, Smith, Thresher & Wang (J. Appl. Mech. 49,
# 1982) and omega is their nondimensional frequency. EA L^2 / EI = 1e7: inextensible for the
# references (axial stretch at lambda = 12 is rhoA Omega^2 L^2 / (3 EA) = 5e-6). The section's
# rotary inertia 1e-5 rhoA L^2 (rotary_inertia: section) and shear flexibility EI / (GA L^2) =
# 1e-6, which the references neglect, lower omega_1 by about 2.5e-5 (Rayleigh's quotient).
# tests/verification/modal_rotating_beam_test.cpp changes the mesh.
analysis:
  type: modal
  modes: 4
  spin: {axis: [0, 0, 1], center: [0, 0, 0], rates: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]}
formulation: {rotary_inertia: section}
sections:
  - {id: s, EA: 1.0e7, GA2: 1.0e6, GA3: 1.0e6, GJ: 1.0, EI2: 1.0, EI3: 1.0, rhoA: 1.0,
     rhoJ: 2.0e-5, rhoI2: 1.0e-5, rhoI3: 1.0e-5}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0]}
members:
  - {id: beam, section: s, from: root, to: tip, elements: 40, e2: [0, 1, 0]}
supports:
  - {node: root, fix: all}
output: {vtk: false}
