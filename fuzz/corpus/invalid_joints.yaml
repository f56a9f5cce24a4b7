analysis: {type: dynamic, t_end: 1}
nodes:
  - {id: ground, position: [0, 0, 0]}
  - {id: a, position: [1, 0, 0], mass: 1, inertia: [1, 1, 1]}
supports:
  - {node: a, fix: all}
joints:
  - {id: j, type: hinge, nodes: [a, grund]}
  - {id: j, type: universal, nodes: [a, a], axes: [[1, 0, 0], [1, 1, 0]]}
  - {id: k, type: revolute, nodes: [a, ground], axis: [0, 0, 1], drive: t}
  - {id: l, type: rigid, nodes: [ground, ground], spring: {stiffness: -1}}
