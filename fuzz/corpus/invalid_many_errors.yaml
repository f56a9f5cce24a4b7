analysis: {type: static, steps: 0, t_end: 2}
sections:
  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI4: 1}
  - {id: t, material: {E: 1, nu: 0.7}, shape: {tube: {outer_radius: 1, inner_radius: 2}}}
nodes:
  - {id: a, position: [0, 0, 0], orientation: {matrix: [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}}
  - {id: a, position: [0, 0]}
  - {id: c, position: [1, 0, 0], orientation: {axis: [0, 0, 0], angle: 1}}
members:
  - {id: m, section: s, from: a, to: c, elements: 3, arc: {center: [0.5, 0, 0]}}
beams:
  - {id: b, nodes: [a, a], section: u}
supports:
  - {node: a, fix: [ux, uq]}
  - {node: a, fix: all}
prescribed:
  - {node: c, rotation: {axis: [0, 0, 1], angle: "sin(x"}}
output: {nodes: [q], elements: non, every: 0}
