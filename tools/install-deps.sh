#!/usr/bin/env bash
# Installs the Debian 12 packages granflow needs, only those missing.
# Runs as root (or through sudo when available).
set -euo pipefail
packages=(build-essential cmake ninja-build git pkg-config
          libeigen3-dev libhdf5-dev libyaml-cpp-dev libboost-dev libboost-filesystem-dev
          googletest libgtest-dev clang libclang-rt-14-dev clang-format clang-tidy
          python3-h5py python3-matplotlib python3-yaml)  # python3-h5py: tools/check_xdmf.py, which the hdf5 writer's tests run; python3-matplotlib, python3-yaml: tools/render.py (pictures) and its test
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "installing: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
