#!/usr/bin/env bash
# The BipedalWalker study's quick protocol (docs/results.md): the four run types of Table 6.1 at the
# scale of configs/bipedal/*_quick.toml, seeds 1..5 each (the thesis ran five), one run after the other with all cores.
# Runs land in results/bipedal/runs/<type>_seed<S>/ (log.csv, config.toml, champion.json, top/);
# an interrupted run is resumed from its checkpoint, a finished one is skipped.
#   scripts/run_quick_study.sh [TPG_BINARY] [SEEDS...]
# Other studies on the same protocol reuse this loop through the environment: CONFIGS (a printf
# pattern for a run type's config, default configs/bipedal/%s_quick.toml), RUNS (the folder of the
# runs, default results/bipedal/runs) and THREADS (default all cores; results do not depend on it).
set -euo pipefail
cd "$(dirname "$0")/.."
tpg=${1:-build/tpg}
shift || true
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3 4 5)
threads=${THREADS:-$(nproc)}
configs=${CONFIGS:-configs/bipedal/%s_quick.toml}
runs=${RUNS:-results/bipedal/runs}
source scripts/lib/run_loop.sh
for seed in "${seeds[@]}"; do
  for kind in gp sbbr tpgr tpgr-sbbr; do
    train_run "$tpg" "$threads" "$(printf "$configs" "$kind")" "$runs/${kind}_seed${seed}" "$seed"
  done
done
