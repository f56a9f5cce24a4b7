title: every joint type, ground on either side, a drive and a spring
analysis: {type: dynamic, t_end: 1}
sections:
  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1, rhoA: 1, rhoJ: 1}
nodes:
  - {id: hub, position: [0, 0, 0], mass: 1, inertia: [1, 1, 1]}
  - {id: arm, position: [1, 0, 0], mass: 1, inertia: [1, 1, 1]}
  - {id: tip, position: [2, 0, 0], orientation: {axis: [0, 0, 1], angle_deg: 90}}
  - {id: bob, position: [2, 0, -1], mass: 1, inertia: [1, 1, 1]}
  - {id: pend, position: [0, 3, 0], mass: 1, inertia: [1, 1, 1]}
  - {id: 7, position: [0, 3, -1], mass: 1, inertia: [1, 1, 1]}
members:
  - {id: m, section: s, from: arm, to: tip, elements: 2}
joints:
  - {id: motor, type: revolute, nodes: [hub, ground], axis: [0, 0, 1], drive: "2*pi*t"}
  - id: slide
    type: prismatic
    nodes: [arm, hub]
    axis: [1, 0, 0]
    spring: {stiffness: 10, damping: 0.1, rest: 0}
  - {id: cardan, type: universal, nodes: [tip, bob], axes: [[0, 1, 0], [1, 0, 0]], at: [2, 0, 0]}
  - {id: ball, type: spherical, nodes: [ground, pend], at: [0, 3, 1]}
  - {id: sleeve, type: cylindrical, nodes: [pend, 7], axis: [0, 0, 1]}
  - {id: 8, type: rigid, nodes: [bob, m/1]}
