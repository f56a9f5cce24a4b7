# The paper's Example 2: a rigid hub with flexible appendages (Kane-type spin-up).
#
# As the paper states it: 13 nodes; a rigid body at node 7 with principal moments of inertia
# I1 = I2 = 2, I3 = 1; point masses 0.05 at nodes 1 and 13; six equal steel members of circular
# section, radius 0.5 in; constant moments 1000 about the hub's b3 axis and 5 about its b1
# axis, in the node frame (follower moments).
#
# What the paper does not give, chosen here (docs/dynamics.md says so too):
# - lengths: every member is 5 in long, three on each side of the hub along x, so each
#   appendage is 15 in; each member is two elements (node numbering 1..13 of the paper is
#   kept: odd nodes end members, even nodes are their midpoints);
# - units: lbf, in, s throughout (steel E = 3.0e7 psi, nu = 0.3, rho = 7.324e-4 lbf s^2/in^4);
#   the paper's numbers 0.05, 2, 1, 1000 and 5 are used as masses (lbf s^2/in), inertias
#   (lbf s^2 in) and moments (lbf in) in these units;
# - the structure is free (no support): the moments spin it up about b3 while the b1 moment
#   tilts the spin axis; the run lasts 0.5 s, about 0.8 of a turn.
# What to look at: x-y projections of the nodes at several times (nodes.csv, the paper's
# Fig. 5); the centre of mass stays at the origin; energy.csv total stays constant.
title: rigid hub with flexible appendages (paper Example 2)

analysis:
  type: dynamic
  t_end: 0.5
  rtol: 1.0e-6
  atol: 1.0e-9

sections:
  - id: steel_rod
    material: {E: 3.0e7, nu: 0.3, rho: 7.324e-4}
    shape: {circle: {radius: 0.5}}

nodes:
  - {id: 1, position: [-15, 0, 0], mass: 0.05}
  - {id: 2, position: [-12.5, 0, 0]}
  - {id: 3, position: [-10, 0, 0]}
  - {id: 4, position: [-7.5, 0, 0]}
  - {id: 5, position: [-5, 0, 0]}
  - {id: 6, position: [-2.5, 0, 0]}
  - {id: 7, position: [0, 0, 0], mass: 0.0, inertia: [2, 2, 1]}
  - {id: 8, position: [2.5, 0, 0]}
  - {id: 9, position: [5, 0, 0]}
  - {id: 10, position: [7.5, 0, 0]}
  - {id: 11, position: [10, 0, 0]}
  - {id: 12, position: [12.5, 0, 0]}
  - {id: 13, position: [15, 0, 0], mass: 0.05}

beams:
  - {id: b1, nodes: [1, 2], section: steel_rod}
  - {id: b2, nodes: [2, 3], section: steel_rod}
  - {id: b3, nodes: [3, 4], section: steel_rod}
  - {id: b4, nodes: [4, 5], section: steel_rod}
  - {id: b5, nodes: [5, 6], section: steel_rod}
  - {id: b6, nodes: [6, 7], section: steel_rod}
  - {id: b7, nodes: [7, 8], section: steel_rod}
  - {id: b8, nodes: [8, 9], section: steel_rod}
  - {id: b9, nodes: [9, 10], section: steel_rod}
  - {id: b10, nodes: [10, 11], section: steel_rod}
  - {id: b11, nodes: [11, 12], section: steel_rod}
  - {id: b12, nodes: [12, 13], section: steel_rod}

loads:
  - node: 7
    moment: [5, 0, 1000]
    frame: node

output:
  every: 0.01
  vtk: false
