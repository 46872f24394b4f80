#!/usr/bin/env bash
# Installs the Debian packages compacta needs, only those that are missing.
# Non-interactive (CI runs it as root with no terminal).
set -euo pipefail
packages=(g++ make cmake ninja-build pkg-config libgtest-dev libgmock-dev libbenchmark-dev
          libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libcairo2-dev
          python3-numpy python3-scipy python3-matplotlib python3-vtk9
          libeigen3-dev  # sparse LDLT of the Newton correction (src/solver_newton.cpp)
          pybind11-dev python3-dev  # the Python module compacta (python/, docs/python.md)
          clang libclang-rt-14-dev  # clang + libFuzzer: the fuzz targets (fuzz/)
          openmpi-bin python3-mpi4py)
# openmpi-bin and python3-mpi4py: the MPI executor of `compacta study` (docs/cluster.md) and
# its tests; setpriv (util-linux, essential) gives study children a parent-death signal.
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
