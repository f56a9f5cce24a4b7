#!/usr/bin/env bash
# Installs the Debian 12 packages that flexdyn needs to build and test, only those missing.
# Usage: bash tools/setup.sh        (as root, or with sudo available)
set -euo pipefail

packages=(
  build-essential cmake pkg-config          # compiler and build tools
  libeigen3-dev                             # fixed-size and sparse linear algebra, Levenberg-Marquardt
  libsundials-dev                           # ARKODE: the Runge-Kutta-Verner 6(5) integrator
  libsuitesparse-dev                        # KLU: the implicit integrator's sparse direct solver
  libspectra-dev                            # Krylov eigensolvers of the modal and buckling analyses
  libyaml-cpp-dev                           # model files
  libmuparser-dev                           # time-function expressions
  libcli11-dev libfmt-dev                   # command line, formatting
  googletest libgtest-dev libbenchmark-dev  # tests and benchmarks
  python3-matplotlib                        # tools/flexdyn-plot, tools/verification_report (/usr/bin/python3)
  python3-vtk9                              # test: VTK itself reads the ParaView files
  pybind11-dev python3-dev python3-numpy    # the Python module (python/, /usr/bin/python3)
  python3-pytest                            # the Python module's tests
  python3-distributed                       # flexdyn.study on a Dask cluster (and its tests)
  python3-pandas                            # Results.to_pandas and study tables (and their tests)
  clang-format                              # test: the sources follow .clang-format
)
if [[ "${FLEXDYN_SETUP_EXTRA:-}" != "" ]]; then
  read -r -a extra <<<"${FLEXDYN_SETUP_EXTRA}"
  packages+=("${extra[@]}")
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  else
    echo "setup: need root (or sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
