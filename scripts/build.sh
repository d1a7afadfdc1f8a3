#!/usr/bin/env bash
# Configures and builds into build/ (Release), or build-asan/ with TPG_SANITIZE=1.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
if [ "${TPG_SANITIZE:-0}" = 1 ]; then
  # -O1 -g1 (line tables): ASan's recommended optimisation, and about half the compile time of -O2 -g
  # (CI time); reports still name file and line.
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
    -DTPG_SANITIZE=ON -DTPG_BUILD_BENCH=OFF >/dev/null
  cmake --build build-asan -j "$jobs" --target tpg_unit_tests tpg
else
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build -j "$jobs"
fi
