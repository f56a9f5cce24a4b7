title: steel rod of 10000 elements, implicit esdirk, 5 fixed steps
analysis: {type: dynamic, t_end: 5.0e-4, integrator: esdirk, step: 1.0e-4}
gravity: [0, 0, -9.81]
sections:
  - id: rod
    material: {E: 2.1e11, nu: 0.3, rho: 7850}
    shape: {circle: {radius: 0.01}}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0]}
members:
  - {id: rod, section: rod, from: root, to: tip, elements: 10000}
supports:
  - {node: root, fix: all}
loads:
  - {node: tip, force: [0, 100, -200]}
output: {every: 1.0e-4, nodes: [tip], elements: none, vtk: false}
