title: steel cantilever struck at the tip, free vibration (pulse_cantilever_modal.yaml, dynamic)
# The cantilever of pulse_cantilever_modal.yaml (steel rod r = 0.01 m, L = 1 m, 16 elements,
# clamped at x = 0) under a 2 ms tip pulse of 1 N along z, then free for 0.7 s (ten periods of
# the first bending mode): tip amplitude 4e-5 m, linear. The implicit integrator with a fixed
# step of 2e-4 s (345 steps per period of mode 1: its period error (omega h)^4 ~ 1e-7) damps the
# unresolved axial and shear modes. tests/verification/modal_dynamic_spectrum_test.cpp compares
# the spectrum of the tip's u_z with the modal analysis.
analysis: {type: dynamic, t_end: 0.7, integrator: esdirk, step: 2.0e-4}
formulation: {rotary_inertia: section}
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
loads:
  - {node: tip, force: [0, 0, 1], scale: "t < 0.002 ? 1 : 0"}
output: {every: 0.001, nodes: [tip], elements: none, vtk: false}
