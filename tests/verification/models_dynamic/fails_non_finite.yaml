# Failure path (MODEL_FORMAT.md exit code 1): the load on the tip becomes NaN at t = 0.5
# (sqrt(-1)). Expected (tests/verification/dynamics_failure_test.cpp): `flexdyn run` exits 1
# with a one-line reason on stderr, summary.json "status": "failed", and the result rows of
# every output time before the failure (t = 0 ... 0.49) already on disk.
title: a load that turns non-finite at t = 0.5
analysis: {type: dynamic, t_end: 1.0}
sections:
  - {id: s, EA: 1.0e4, GA2: 1.0e4, GA3: 1.0e4, GJ: 10, EI2: 10, EI3: 10, rhoA: 1.0,
     rhoJ: 0.02, rhoI2: 0.01, rhoI3: 0.01}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0]}
members:
  - {id: rod, section: s, from: root, to: tip, elements: 2}
supports:
  - {node: root, fix: all}
loads:
  - {node: tip, force: [0, 1, 0], scale: "t < 0.5 ? 1 : sqrt(-1)"}
output: {every: 0.01, vtk: false}
