#!/usr/bin/env bash
# Installs the Debian 12 packages depostress needs, only those missing, in one apt-get call.
# Idempotent: a second run with everything present does nothing and touches no network.
# Set DEPOSTRESS_NO_FEM=1 to skip deal.II (the production path builds without it).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libhdf5-openmpi-dev libhdf5-dev libfftw3-dev
  libtomlplusplus-dev libcli11-dev libgtest-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  gmsh libgmsh-dev
  python3-matplotlib python3-h5py python3-numpy
  # make fuzz: Debian's clang with its libFuzzer/ASan runtimes (libclang_rt.fuzzer-x86_64.a is in
  # libclang-rt-14-dev, only recommended by clang-14) and clang's OpenMP runtime (libomp.so, omp.h).
  clang-14 libclang-rt-14-dev libomp-14-dev
  # verification/layered_reference: the extended-precision layered-elasticity reference (mpmath).
  python3-mpmath
  # the Python module (python/): pybind11 and the headers of Debian's python3; pytest for its tests
  pybind11-dev python3-dev python3-pytest
)
if [ "${DEPOSTRESS_NO_FEM:-0}" != "1" ]; then
  packages+=(libdeal.ii-dev)
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [ "$status" = "install ok installed" ] || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing package(s): ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
