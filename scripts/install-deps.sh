#!/usr/bin/env bash
# Installs every Debian 12 package reactdem needs to build, test and plot. Idempotent: packages
# already present are skipped, so a second run does nothing. Run as root (or with sudo).
#   scripts/install-deps.sh            build + test + plotting dependencies
#   scripts/install-deps.sh --peers    also the peer codes used by bench/ (lammps, yade) and ParaView
#                                      (paraview, python3-paraview, xvfb) for the XDMF checks
set -euo pipefail
pkgs=(build-essential cmake g++ pkg-config git
      libeigen3-dev libyaml-cpp-dev libhdf5-dev libcli11-dev libfmt-dev libspdlog-dev
      nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
      libsundials-dev libnlopt-cxx-dev libcgal-dev libboost-dev libssl-dev
      python3 python3-numpy python3-matplotlib python3-h5py)
if [[ "${1:-}" == "--peers" ]]; then pkgs+=(lammps openmpi-bin valgrind yade paraview python3-paraview xvfb xauth); fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then echo "install-deps: all ${#pkgs[@]} packages present"; exit 0; fi
echo "install-deps: installing ${missing[*]}"
SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
