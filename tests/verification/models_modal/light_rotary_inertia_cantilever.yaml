title: clamped cantilever with a very small section rotary inertia (no rigid-body mode)
# L = EI = rhoA = 1, 40 elements, clamped at x = 0, rotary inertia 1e-7 rhoA L^2 lumped as the
# section's (rotary_inertia: section). The clamped beam has no rigid-body mode; its first
# bending pair is omega = 3.5153 (Euler-Bernoulli 3.5160). A rigid-body threshold relative to
# max(K_ii / M_ii) alone is set here by the stiff, light rotation dofs (GA l0 / 2 against
# rhoI l0: ratio ~5e13, threshold omega^2 = 50) and once took that pair for rigid-body modes.
# tests/verification/modal_beam_frequency_test.cpp,
# ModalBeamFrequency.LightRotaryInertiaLeavesTheClampedBeamWithoutRigidModes.
analysis: {type: modal, modes: 4}
formulation: {rotary_inertia: section}
sections:
  - {id: s, EA: 1.0e7, GA2: 1.0e7, GA3: 1.0e7, GJ: 1.0, EI2: 1.0, EI3: 1.0, rhoA: 1.0,
     rhoJ: 2.0e-7, rhoI2: 1.0e-7, rhoI3: 1.0e-7}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0]}
members:
  - {id: beam, section: s, from: root, to: tip, elements: 40}
supports:
  - {node: root, fix: all}
output: {vtk: false}
