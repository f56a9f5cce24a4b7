title: spin-up of a flexible beam
analysis: {type: dynamic, t_end: 15, rtol: 1.0e-7, max_step: 0.1}
rotations: {parameters: euler}
formulation: {kinematics: relative, inertia: conserving}
gravity: [0, 0, -9.81]
sections:
  - id: rod
    material: {E: 2.1e11, nu: 0.3, rho: 7850}
    shape: {circle: {radius: 0.01}}
  - id: bar
    material: {E: 7.0e10, G: 2.6e10, rho: 2700}
    shape: {rectangle: {width: 0.02, height: 0.01}}
    shear_factor: 0.85
  - id: pipe
    material: {E: 1.0e9, nu: 0.25}
    shape: {tube: {outer_radius: 0.05, inner_radius: 0.04}}
    rhoA: 1.5
nodes:
  - id: hub
    position: [0, 0, 0]
    orientation: {axis: [0, 0, 1], angle_deg: 30}
    mass: 1
    inertia: [1, 1, 2]
  - id: tip
    position: [10, 0, 0]
    orientation: {matrix: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}
    velocity: [0, 0, 0]
    angular_velocity: [0, 0, 0]
  - {id: 3, position: [10, 5, 0]}
members:
  - {id: blade, section: rod, from: hub, to: tip, elements: 10, e2: [0, 1, 0]}
  - {id: ring, section: pipe, from: tip, to: 3, elements: 4, arc: {center: [12.5, 2.5, 0]}}
beams:
  - {id: brace, nodes: [hub, 3], section: bar}
supports:
  - {node: hub, fix: translations}
prescribed:
  - node: hub
    rotation: {axis: [0, 0, 1], angle: "0.4*(t^2/2 + (15/(2*pi))^2*(cos(2*pi*t/15)-1))"}
loads:
  - {node: tip, force: [0, 0, 1], frame: node, scale: "t < 1 ? t : 1"}
output:
  dir: spin_out
  every: 0.05
  nodes: [hub, tip, blade/5]
  elements: [blade, brace]
  vtk: false
