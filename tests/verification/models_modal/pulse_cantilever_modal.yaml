title: steel cantilever, natural frequencies (modal analysis of pulse_cantilever_dynamic.yaml)
# The structure of pulse_cantilever_dynamic.yaml, unloaded: its first bending pair.
analysis: {type: modal, modes: 2}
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
output: {vtk: false}
