# A shallow circular arch, hinged at both ends about z, under a load at its crown that is more
# than twice its limit load (about 0.83). Load control cannot pass a limit point: step 1
# (factor 0.25, P = 0.5) converges, step 2 cuts its increment 12 times against the limit
# (factor 0.413) and fails; with only 4 Newton iterations per increment the solver cannot jump
# to the snapped-through branch either. Used by tests/app/cli_test.cpp: `flexdyn run` must exit
# 1, keep the rows of load factors 0 and 0.25 and write summary.json with "status": "failed".
title: shallow arch beyond its limit load

analysis:
  type: static
  steps: 4
  max_iterations: 4

sections:
  - {id: s, EA: 1.0e4, GA2: 1.0e4, GA3: 1.0e4, GJ: 10.0, EI2: 1.0, EI3: 1.0}

nodes:
  - {id: left, position: [-1, 0, 0]}
  - {id: right, position: [1, 0, 0]}

members:
  - {id: arch, section: s, from: left, to: right, elements: 10, arc: {center: [0, -10, 0]}}

supports:   # hinges about the node axis b3 = z: rotations about b1 and b2 held
  - {node: left, fix: [ux, uy, uz, rx, ry]}
  - {node: right, fix: [ux, uy, uz, rx, ry]}

loads:
  - {node: arch/5, force: [0, -2.0, 0]}

output:
  vtk: false
