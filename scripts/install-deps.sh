#!/usr/bin/env bash
# Install every Debian 12 package granlc needs to build, test and plot.
# Idempotent: skips apt entirely when all packages are already present.
set -euo pipefail
PKGS=(
  build-essential cmake pkg-config
  libsundials-dev libeigen3-dev libfftw3-dev libhdf5-dev hdf5-tools libgsl-dev
  libopenmpi-dev openmpi-bin
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libtomlplusplus-dev libfmt-dev nlohmann-json3-dev
  zlib1g-dev
  lammps liggghts
  python3-numpy python3-scipy python3-h5py python3-matplotlib
  python3-dev pybind11-dev python3-pytest
  chromium chromium-driver fonts-dejavu-core
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PKGS[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
