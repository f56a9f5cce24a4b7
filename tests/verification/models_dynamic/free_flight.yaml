# Free-flying beam (REFERENCE.md section 5, grade A): no supports, no gravity. A force and a
# moment act on end node `a` during 0 <= t < 0.1 only, then the beam flies freely, spinning and
# vibrating. Expected (tests/verification/dynamics_free_flight_test.cpp): total linear momentum
# after the pulse = impulse F * 0.1 = (0, 0.2, 0.1); kinetic + strain energy and the angular
# momentum about the origin constant after the pulse; energy.csv total = kinetic + strain -
# external_work = 0 throughout (the work of the pulse is integrated with the state).
title: free-flying beam, force and moment pulse
analysis: {type: dynamic, t_end: 2.0, rtol: 1.0e-9, atol: 1.0e-12}
sections:
  - {id: soft, EA: 1.0e4, GA2: 1.0e4, GA3: 1.0e4, GJ: 50, EI2: 100, EI3: 100,
     rhoA: 1.0, rhoJ: 0.02, rhoI2: 0.01, rhoI3: 0.01}
nodes:
  - {id: a, position: [0, 0, 0]}
  - {id: b, position: [2, 0, 0]}
members:
  - {id: beam, section: soft, from: a, to: b, elements: 4}
loads:
  - {node: a, force: [0, 2, 1], moment: [0.5, 0, 0.3], scale: "t < 0.1 ? 1 : 0"}
output: {every: 0.01, elements: none, vtk: false}
