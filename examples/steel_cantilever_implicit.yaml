# A stiff structure for the implicit integrator: a 1 m steel rod of radius 10 mm, clamped at
# one end, released straight under gravity at t = 0 (SI units).
#
# Its tip swings between 0 and about twice the static deflection q L^4 / (8 EI) = 1.83 mm
# (q = rho A g = 24.2 N/m, EI = 1649 N m^2) at the first bending frequency, 14.5 Hz. The
# axial and shear modes of the 16 elements are a thousand times faster (up to 2e5 rad/s):
# the explicit integrator (`integrator: verner`) must resolve them and takes 177 000 steps,
# 8 s; the L-stable implicit one with a fixed step of 1 ms (70 steps per bending period)
# damps them and takes 1000 steps, under 1 s, with the tip within 5e-4 of the deflection of
# the explicit run (docs/dynamics.md, "The implicit integrator"; docs/performance.md).
# What to look at: nodes.csv, the tip's uz; energy.csv, whose total drifts down by about
# 4e-5 of the kinetic plus strain energy: the numerical damping of the unresolved modes.
title: steel cantilever under gravity, implicit integrator
analysis:
  type: dynamic
  t_end: 1.0
  integrator: esdirk
  step: 1.0e-3
gravity: [0, 0, -9.81]
sections:
  - id: rod
    material: {E: 2.1e11, nu: 0.3, rho: 7850}
    shape: {circle: {radius: 0.01}}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0]}
members:
  - {id: rod, section: rod, from: root, to: tip, elements: 16}
supports:
  - {node: root, fix: all}
output: {every: 0.002, nodes: [tip], vtk: false}
