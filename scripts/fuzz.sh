#!/usr/bin/env bash
# Runs each libFuzzer harness (clang, ASan + UBSan; built into build-asan/ with the sanitized unit
# tests by `TPG_SANITIZE=1 scripts/build.sh`, which this calls) on its committed seed corpus
# (fuzz/corpus/<reader>/). New inputs go to a scratch folder, never into the corpus.
#   scripts/fuzz.sh              the CI run: fixed -seed and -runs (deterministic, under a minute each)
#   TPG_FUZZ_SECONDS=3600 scripts/fuzz.sh   the long run: that many seconds per reader
# A crash, sanitizer report, leak, timeout (10 s an input) or memory use above 2 GB is a finding:
# libFuzzer stops, writes the input as build-asan/fuzz-findings/<reader>/crash-* (or oom-*, timeout-*) and
# this script fails.
set -euo pipefail
cd "$(dirname "$0")/.."
TPG_SANITIZE=1 scripts/build.sh
# Runs per reader for about 20 s each on one core (the agent reader builds an environment per input).
declare -A default_runs=([config]=100000 [agent]=30000 [wad]=100000)
for reader in config agent wad; do
  runs=${TPG_FUZZ_RUNS:-${default_runs[$reader]}}
  scratch=build-asan/fuzz-scratch/$reader
  findings=build-asan/fuzz-findings/$reader
  rm -rf "$scratch"
  mkdir -p "$scratch" "$findings"
  budget=(-seed=1 -runs="$runs")
  [ -n "${TPG_FUZZ_SECONDS:-}" ] && budget=(-seed=1 -max_total_time="$TPG_FUZZ_SECONDS")
  echo "fuzz_$reader: ${budget[*]}"
  rc=0
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    build-asan/fuzz/fuzz_$reader "${budget[@]}" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$findings/" -print_final_stats=1 "$scratch" "fuzz/corpus/$reader" >"$findings/log.txt" 2>&1 || rc=$?
  grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb|SUMMARY|==[0-9]+==ERROR)" "$findings/log.txt" || true
  if [ "$rc" -ne 0 ]; then
    tail -n 40 "$findings/log.txt" >&2
    echo "fuzz_$reader: finding (exit $rc), see $findings/" >&2
    exit 1
  fi
done
