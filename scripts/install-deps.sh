#!/usr/bin/env bash
# Installs everything latdem needs to build, test and plot, from Debian's
# packages, and the packages named as arguments (what the benchmarks and the
# fuzzer need beside it):  scripts/install-deps.sh [PACKAGE ...]
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev libeigen3-dev
  libgtest-dev libgmock-dev libmpfr-dev
  libsuitesparse-dev libblas3
  libcgal-dev libgmsh-dev
  python3 python3-matplotlib python3-numpy
  pybind11-dev python3-dev python3-pytest
  python3-vtk9
  libopenmpi-dev openmpi-bin
  "$@"
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
