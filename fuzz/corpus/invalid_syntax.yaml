analysis: {type: static
nodes: [
  - {id: a
