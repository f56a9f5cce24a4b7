# Bad input (MODEL_FORMAT.md exit code 2): node `loose` can translate but has no mass (its
# beam has rhoA = 0 and it carries no point mass), so the equations of motion are singular.
# Expected (tests/verification/dynamics_failure_test.cpp): `flexdyn run` exits 2 with a
# message naming the file and the node.
title: a free node without mass
analysis: {type: dynamic, t_end: 1.0}
sections:
  - {id: massless, EA: 1.0e4, GA2: 1.0e4, GA3: 1.0e4, GJ: 10, EI2: 10, EI3: 10}
nodes:
  - {id: base, position: [0, 0, 0]}
  - {id: loose, position: [1, 0, 0]}
beams:
  - {id: b1, nodes: [base, loose], section: massless}
supports:
  - {node: base, fix: all}
output: {vtk: false}
