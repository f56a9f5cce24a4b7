#!/bin/bash
# A parameter study of examples/steel_cantilever_implicit.yaml as a Slurm job array
# (docs/studies.md, "Batch schedulers"): 16 array tasks, one case each, the grid of 4 Young's
# moduli by 4 rod radii. Task N writes its results into runs/case_000N; the grid is in the
# order of flexdyn.study's mode "grid" (the last key fastest), so case N is the same case in
# both.
#
#   sbatch examples/studies/slurm_array.sh               # from the repository's top directory
#   sbatch examples/studies/slurm_array.sh --set analysis.t_end=0.5   # more options for `run`
#
# The environment may name the program (FLEXDYN, default: flexdyn on PATH, else build/flexdyn),
# the model (MODEL) and the result root (RUNS, default runs). Outside Slurm, one task runs as
# SLURM_ARRAY_TASK_ID=5 bash examples/studies/slurm_array.sh
#SBATCH --job-name=flexdyn-study
#SBATCH --array=0-15
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=00:10:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# Under sbatch the script runs from a copy in Slurm's spool directory: the model is then found
# from the submission directory.
if [[ ! -f "$here/../steel_cantilever_implicit.yaml" && -n "${SLURM_SUBMIT_DIR:-}" ]]; then
  here="$SLURM_SUBMIT_DIR/examples/studies"
fi
flexdyn=${FLEXDYN:-$(command -v flexdyn || echo build/flexdyn)}
model=${MODEL:-$here/../steel_cantilever_implicit.yaml}
runs=${RUNS:-runs}

E_values=(7.0e10 1.1e11 1.6e11 2.1e11)   # sections.rod.material.E, Pa
radii=(0.008 0.010 0.012 0.014)          # sections.rod.shape.circle.radius, m

id=${SLURM_ARRAY_TASK_ID:?"run as a Slurm array task, or set SLURM_ARRAY_TASK_ID (0-15)"}
if (( id < 0 || id >= ${#E_values[@]} * ${#radii[@]} )); then
  echo "slurm_array.sh: task $id outside the grid 0-$(( ${#E_values[@]} * ${#radii[@]} - 1 ))" >&2
  exit 2
fi
E=${E_values[id / ${#radii[@]}]}
radius=${radii[id % ${#radii[@]}]}
case_dir=$(printf '%s/case_%04d' "$runs" "$id")

echo "case $id: E=$E radius=$radius -> $case_dir"
exec "$flexdyn" run "$model" --set sections.rod.material.E="$E" \
  --set sections.rod.shape.circle.radius="$radius" --out "$case_dir" --quiet "$@"
