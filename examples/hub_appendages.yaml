# The paper's Example 2: a rigid hub with flexible appendages (Kane-type spin-up).
#
# As the paper states it: 13 nodes; a rigid body at node 7 with principal moments of inertia
# I1 = I2 = 2, I3 = 1; concentrated masses of 0.05 pounds at nodes 1 and 13; six equal steel
# members of circular section, radius 0.5 in; constant moments of 1000 in kips about the hub's
# b3 axis and 5 in kips about its b1 axis, in the node frame (follower moments).
#
# Units: lbf, in, s throughout, and the paper's numbers read in them:
# - moments: 1000 in kips = 1.0e6 lbf in about b3, 5 in kips = 5.0e3 lbf in about b1, as
#   printed (kip = 1000 lbf);
# - tip masses: "0.05 pounds" is a weight (or a mass of 0.05 lbm, the same thing), so the mass
#   is 0.05 / 386.09 = 1.29504e-4 lbf s^2/in. A mass of 0.05 lbf s^2/in would weigh 19.3 lb,
#   six times an appendage (3.3 lb), which nobody would call "0.05 pounds";
# - hub inertias: printed "in^4", the unit of an area moment, which a rigid body's inertia
#   cannot have; read as lbf s^2 in, the inertia unit of these units (I1 = I2 = 2 I3 = 2 lbf
#   s^2 in is a solid steel cylinder of radius 3.1 in and length 9.3 in; read as lb in^2 they
#   would be 386 times smaller, a cylinder of radius 0.94 in, hardly wider than the rods). The
#   hub has no translational mass of its own (the paper gives none);
# - steel: E = 3.0e7 psi, nu = 0.3, rho = 0.2836 lb/in^3 / 386.09 = 7.345e-4 lbf s^2/in^4.
# What the paper does not give, chosen here (docs/dynamics.md says so too):
# - lengths: every member is 5 in long, three on each side of the hub along x, so each
#   appendage is 15 in; each member is two elements (node numbering 1..13 of the paper is
#   kept: odd nodes end members, even nodes are their midpoints). With 8 elements per member
#   the tip at t_end is 0.44 in (3 % of the arm) from this mesh's: fine for a qualitative figure;
# - the structure is free (no support): the b3 moment spins it up while the b1 moment tilts
#   the spin axis slightly;
# - the run lasts 3 ms: the hub turns 154 degrees, the appendages bend back and lag behind it
#   (the tips up to 82 degrees behind the hub's b1 axis at 2.4 ms) and then begin to whip
#   forward. With these loads the root bending strain reaches 17 % (more in finer meshes), far
#   beyond any steel's yield: the model is elastic, as the paper's is, and follows its data.
# Cost: the explicit verner integrator takes about 620 steps, under 0.1 s.
# What to look at: x-y projections of the nodes at several times (nodes.csv, the paper's
# Fig. 5); the centre of mass stays at the origin; energy.csv total stays constant.
title: rigid hub with flexible appendages (paper Example 2)

analysis:
  type: dynamic
  t_end: 0.003
  rtol: 1.0e-6
  atol: 1.0e-9

sections:
  - id: steel_rod
    material: {E: 3.0e7, nu: 0.3, rho: 7.345e-4}
    shape: {circle: {radius: 0.5}}

nodes:
  - {id: 1, position: [-15, 0, 0], mass: 1.29504e-4}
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
  - {id: 13, position: [15, 0, 0], mass: 1.29504e-4}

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
    moment: [5.0e3, 0, 1.0e6]
    frame: node

output:
  every: 1.0e-4
  vtk: true
