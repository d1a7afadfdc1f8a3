#!/usr/bin/env bash
# Mean scores of the reference policies (idle, random, scripted) on the five ViZDoom scenarios over
# seeds 0..N-1 (default 100), as the markdown table in docs/fidelity.md. Frame skip 4 (the default).
#   scripts/vizdoom_reference_scores.sh [TPG_BINARY] [EPISODES] [POLICIES] [ENV_PARAM...]
# POLICIES (default "idle random scripted") may add random-atomic (a uniform atomic action, TPGd's
# action space: with ENV_PARAM atomic_actions=combinations every subset of the task's buttons) and
# hold:BUTTON; each ENV_PARAM (KEY=VALUE, e.g. sim=1) is passed to every episode.
set -euo pipefail
cd "$(dirname "$0")/.."
tpg=${1:-build/tpg}
n=${2:-100}
policies=(${3:-idle random scripted})
params=()
for kv in "${@:4}"; do params+=(--env-param "$kv"); done
echo "| scenario | policy | mean | sd | median | min | max | mean steps |"
echo "|---|---|---|---|---|---|---|---|"
for s in Basic DefendCenter DefendLine HealthGathering TakeCover; do
  for p in "${policies[@]}"; do
    "$tpg" play "Vizdoom$s-v0" --policy "$p" --episodes "$n" --seed 0 --json "${params[@]}" |
      python3 -c '
import json, sys
j = json.load(sys.stdin)
steps = sum(j["lengths"]) / len(j["lengths"])
print("| %s | %s | %.2f | %.2f | %.1f | %.1f | %.1f | %.1f |" % (sys.argv[1], sys.argv[2], j["mean"], j["std"], j["median"], j["min"], j["max"], steps))
' "Vizdoom$s-v0" "$p"
  done
done
