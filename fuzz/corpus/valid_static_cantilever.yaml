analysis:
  type: static
  steps: 4
  solver: levenberg-marquardt
  tolerance: 1.0e-9
  max_iterations: 50
sections:
  - {id: s, EA: 1.0e4, GA2: 1.0e4, GA3: 1.0e4, GJ: 1.0e2, EI2: 2, EI3: 2, rhoA: 1}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0], mass: 0.5}
members:
  - {id: beam, section: s, from: root, to: tip, elements: 5}
supports:
  - {node: root, fix: all}
  - {node: beam/2, fix: [uz, rx]}
loads:
  - {node: tip, moment: [0, 0, 25.132741228718345], frame: global}
output: {nodes: all, elements: none}
