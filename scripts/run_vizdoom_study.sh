#!/usr/bin/env bash
# The chapter 5 study's quick protocol (docs/results.md, chapter 5): configs/vizdoom/<kind>_quick.toml
# for each kind and seed, one run after the other. Runs land in results/vizdoom/runs/<kind>_seed<S>/
# (log.csv, config.toml, champion.json, top/, memory.json, and agents.tar.xz: champion.json and top/
# packed, the form committed; scripts/vizdoom_agents.sh); an interrupted run is resumed from its
# checkpoint, a finished one is skipped. Results do not depend on THREADS.
#   scripts/run_vizdoom_study.sh TPG_BINARY THREADS "KINDS" SEEDS...
#   scripts/run_vizdoom_study.sh build/tpg 2 "tpgd tpgr" 1 2 3 4 5                       # the study
#   scripts/run_vizdoom_study.sh build/tpg 2 "tpgr_quick_memory_off tpgr_quick_memory_episode" 1 2 3  # ablation
# A kind is a config name under configs/vizdoom/ without .toml; "_quick" is appended when missing.
# RUNS=DIR puts the runs under DIR instead of results/vizdoom/runs (the fixed protocol's runs:
#   RUNS=results/vizdoom/fair scripts/run_vizdoom_study.sh build/tpg 2 "tpgd_fair tpgr_fair" 1 2 3 4 5).
# A kind ending in _tenth is taken as it is and its runs are named by the type alone (issue 35's
# tenth protocol: RUNS=results/vizdoom/tenth scripts/run_vizdoom_study.sh build/tpg 1 "tpgr_tenth" 1
# gives results/vizdoom/tenth/tpgr_seed1/).
set -euo pipefail
cd "$(dirname "$0")/.."
tpg=${1:-build/tpg}
threads=${2:-$(nproc)}
kinds=(${3:-tpgd tpgr})
shift 3 || true
seeds=("$@")
runs=${RUNS:-results/vizdoom/runs}
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3 4 5)
source scripts/lib/run_loop.sh
for seed in "${seeds[@]}"; do
  for kind in "${kinds[@]}"; do
    cfg=$kind; [[ $cfg == *_quick* || $cfg == *_tenth ]] || cfg=${kind}_quick
    name=${kind%_quick}; name=${name%_tenth}; name=${name/_quick_/_}
    train_run "$tpg" "$threads" "configs/vizdoom/${cfg}.toml" "${runs}/${name}_seed${seed}" "$seed" \
      scripts/vizdoom_agents.sh pack
  done
done
