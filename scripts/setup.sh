#!/usr/bin/env bash
# Installs every build and run dependency from Debian 12 packages (run as root). Idempotent.
set -euo pipefail
packages=(
  build-essential cmake ninja-build git pkg-config
  libtbb-dev libfmt-dev nlohmann-json3-dev libtomlplusplus-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libbox2d-dev libcairo2-dev libgif-dev
  python3-numpy python3-matplotlib python3-scipy python3-dev pybind11-dev graphviz valgrind
  freedoom
  clang libclang-rt-14-dev
  libopenmpi-dev openmpi-bin
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
