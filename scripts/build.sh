#!/usr/bin/env bash
# Configures and builds into build/ (Release, gcc), or build-asan/ (clang, ASan + UBSan, with the fuzz
# harnesses) with TPG_SANITIZE=1.
#   scripts/build.sh        everything: the tpg command, the Python module, tests and benchmarks
#   scripts/build.sh main   only the tpg command and the Python module (the main job; no test packages)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
what=${1:-all}
case $what in all|main) ;; *) echo "scripts/build.sh: unknown argument '$what'; expected nothing or main" >&2; exit 2;; esac
if [ "${TPG_SANITIZE:-0}" = 1 ]; then
  # The unit tests, the tpg command and the libFuzzer harnesses (scripts/fuzz.sh) under ASan + UBSan,
  # built by clang: gcc took 2-3.5x as long to compile the sanitized code (545 s of CI's 1,280 for
  # this build alone, 2026-12-24), and the fuzz harnesses need clang anyway, so the library is
  # compiled once for both. -O1 -g1 (line tables): ASan's recommended optimisation; reports still name
  # file and line. A folder configured by another compiler is started afresh.
  if [ -f build-asan/CMakeCache.txt ] && ! grep -q '^CMAKE_CXX_COMPILER:.*clang++' build-asan/CMakeCache.txt; then
    rm -rf build-asan
  fi
  CC=clang CXX=clang++ cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
    -DTPG_SANITIZE=ON -DTPG_FUZZ=ON -DTPG_BUILD_BENCH=OFF >/dev/null
  cmake --build build-asan -j "$jobs" --target tpg_unit_tests tpg fuzz_config fuzz_agent fuzz_wad
elif [ "$what" = main ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DTPG_BUILD_TESTS=OFF -DTPG_BUILD_BENCH=OFF >/dev/null
  targets=(tpg)
  if cmake --build build --target help | grep -q '^tpgr_python:'; then targets+=(tpgr_python); fi
  cmake --build build -j "$jobs" --target "${targets[@]}"
else
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DTPG_BUILD_TESTS=ON -DTPG_BUILD_BENCH=ON >/dev/null
  cmake --build build -j "$jobs"
fi
