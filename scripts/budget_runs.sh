#!/usr/bin/env bash
# The budget curve's runs (docs/results.md, issue 33 item 2): configs/bipedal/budget_tpgr.toml for
# each seed, one after the other, into results/bipedal/budget/main_seed<S>/ (log beside it as
# main_seed<S>.train.log). A finished run (its `done` file) is skipped; one with a checkpoint
# (checkpoint.json, or the committed checkpoint.json.xz, unpacked first) is resumed.
#   scripts/budget_runs.sh [TPG_BINARY] [SEED...]     (default build/tpg, seeds 1 2 3)
set -euo pipefail
cd "$(dirname "$0")/.."
tpg=build/tpg
if [ $# -gt 0 ] && [ -x "$1" ] && [ ! -d "$1" ]; then tpg=$1; shift; fi
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3)
for s in "${seeds[@]}"; do
  out=results/bipedal/budget/main_seed$s
  if [ -f "$out/done" ]; then echo "done: $out"; continue; fi
  if [ ! -f "$out/checkpoint.json" ] && [ -f "$out/checkpoint.json.xz" ]; then xz -dk "$out/checkpoint.json.xz"; fi
  start=$(date +%s)
  if [ -f "$out/checkpoint.json" ]; then
    "$tpg" train --resume "$out" --threads 2 >> "$out.train.log" 2>&1
  else
    "$tpg" train configs/bipedal/budget_tpgr.toml --out "$out" --seed "$s" --threads 2 > "$out.train.log" 2>&1
  fi
  echo "$(( $(date +%s) - start )) s wall (this part) on 2 threads ($(uname -n))" > "$out/done"
  rm -f "$out/checkpoint.json.xz"
  echo "finished $out"
done
