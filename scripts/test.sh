#!/usr/bin/env bash
# Installs, builds and runs every test: the Release unit + learning tests, then the unit tests under
# AddressSanitizer + UndefinedBehaviorSanitizer (the learning tests stay out of the sanitizer build:
# they are fixed-seed trainings that would take many minutes under ASan), then a short fixed-seed
# libFuzzer run of each file reader (scripts/fuzz.sh, whose harnesses the sanitizer build holds).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --test
scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
if [ "${TPG_SKIP_SANITIZE:-0}" != 1 ]; then
  TPG_SANITIZE=1 scripts/build.sh
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -L unit
fi
if [ "${TPG_SKIP_FUZZ:-0}" != 1 ]; then
  scripts/fuzz.sh
fi
