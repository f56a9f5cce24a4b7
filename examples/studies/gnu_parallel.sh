#!/bin/bash
# A parameter study of examples/steel_cantilever_implicit.yaml with GNU parallel
# (docs/studies.md, "Batch schedulers"): one `flexdyn run --set` per Young's modulus, as many
# at once as there are cores, each into runs/E_<value>.
#
#   bash examples/studies/gnu_parallel.sh                          # from the repository's top
#   bash examples/studies/gnu_parallel.sh --set analysis.t_end=0.5 # more options for `run`
#
# Without GNU parallel (Debian: apt-get install parallel) the same commands run one after the
# other in a shell loop. The environment may name the program (FLEXDYN, default: flexdyn on
# PATH, else build/flexdyn), the model (MODEL) and the result root (RUNS, default runs).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
flexdyn=${FLEXDYN:-$(command -v flexdyn || echo build/flexdyn)}
model=${MODEL:-$here/../steel_cantilever_implicit.yaml}
runs=${RUNS:-runs}
values=(7e10 2.1e11)   # sections.rod.material.E, Pa

if command -v parallel > /dev/null; then
  parallel "$flexdyn" run "$model" --set sections.rod.material.E={} --out "$runs"/E_{} --quiet \
    "$@" ::: "${values[@]}"
else
  for E in "${values[@]}"; do
    "$flexdyn" run "$model" --set sections.rod.material.E="$E" --out "$runs/E_$E" --quiet "$@"
  done
fi
