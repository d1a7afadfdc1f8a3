#!/usr/bin/env bash
# Runs of a step-budget config with snapshots, one seed after the other (docs/results.md, issue 33):
# CONFIG for each seed into DIR/<PREFIX><S>/, its log beside it as DIR/<PREFIX><S>.train.log. A
# finished run (its `done` file) is skipped; one with a checkpoint (checkpoint.json, or the
# committed checkpoint.json.xz) is resumed. Then `scripts/budget_curve.sh DIR/<PREFIX>*` gives the
# budget curve.
#   scripts/budget_runs.sh [TPG_BINARY] [--config CONFIG] [--dir DIR] [--prefix PREFIX] [--threads T] [SEED...]
# Defaults: build/tpg, configs/bipedal/budget_tpgr.toml, results/bipedal/budget, main_seed, 2 threads,
# seeds 1 2 3 (results do not depend on the threads; two of these side by side with --threads 1 use
# 2 cores as well as one with 2).
# The survivor-episodes runs (item 1): --config configs/bipedal/survivor_tpgr.toml --dir
# results/bipedal/survivor --prefix tpgr_seed.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/run_loop.sh
tpg=build/tpg
if [ $# -gt 0 ] && [ -x "$1" ] && [ ! -d "$1" ]; then tpg=$1; shift; fi
config=configs/bipedal/budget_tpgr.toml dir=results/bipedal/budget prefix=main_seed threads=2
seeds=()
while [ $# -gt 0 ]; do
  case $1 in
    --config) config=$2; shift 2 ;;
    --dir) dir=$2; shift 2 ;;
    --prefix) prefix=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    -*) echo "scripts/budget_runs.sh: unknown option $1" >&2; exit 2 ;;
    *) seeds+=("$1"); shift ;;
  esac
done
[ -f "$config" ] || { echo "scripts/budget_runs.sh: no config $config" >&2; exit 2; }
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3)
mkdir -p "$dir"
for s in "${seeds[@]}"; do
  out=$dir/$prefix$s
  train_run "$tpg" "$threads" "$config" "$out" "$s" >> "$out.train.log" 2>&1
  echo "$out: $(cat "$out/done")"
done
