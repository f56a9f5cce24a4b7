title: Campbell diagram of a uniform blade spinning about its root
# A uniform cantilever blade, 1 long, clamped at the axis of rotation, spinning about global z
# at the rates below: one set of modes per rate, each about the blade's steady state stretched
# by the centrifugal load (docs/modal.md). Units with EI = rhoA = L = 1, so a rate is the
# nondimensional speed Omega sqrt(rhoA L^4 / EI) and omega the nondimensional frequency of
# Wright, Smith, Thresher and Wang (J. Appl. Mech. 49, 1982): flapwise (out of the plane of
# rotation, uz) 3.5160 at rest (1.875104^2, Euler-Bernoulli) rising to 13.1702 at 12; chordwise
# (in the plane, uy) softened by the spin, omega_c^2 = omega_f^2 - Omega^2. EA L^2 / EI = 1e7:
# the blade is as inextensible as the references assume.
#   build/flexdyn run examples/rotating_blade_campbell.yaml
#   tools/flexdyn-plot examples/rotating_blade_campbell_out     (campbell.png)
analysis:
  type: modal
  modes: 4
  spin: {axis: [0, 0, 1], center: [0, 0, 0], rates: [0, 2, 4, 6, 8, 10, 12]}
sections:
  - {id: blade, EA: 1.0e7, GA2: 1.0e7, GA3: 1.0e7, GJ: 1.0, EI2: 1.0, EI3: 1.0,
     rhoA: 1.0, rhoJ: 1.0e-6, rhoI2: 5.0e-7, rhoI3: 5.0e-7}
formulation: {rotary_inertia: section}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0]}
members:
  - {id: blade, section: blade, from: root, to: tip, elements: 40}
supports:
  - {node: root, fix: all}
