#!/usr/bin/env bash
# k-seed learning experiment (not a test): trains each configs/learning/ config with seeds 1..K and
# reports how often the learning target is met on 100 held-out episodes (seeds 0..99).
# Usage: bench/learning_seeds.sh [K=10] [THREADS=2]    (build first: scripts/build.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
K=${1:-10}
THREADS=${2:-2}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
declare -A target=([cartpole_tpgd]=">= 475" [mountaincar_tpgr]="> 90" [pendulum_tpgr]="> -400")
for name in cartpole_tpgd mountaincar_tpgr pendulum_tpgr; do
  ok=0
  means=()
  for s in $(seq 1 "$K"); do
    build/tpg train "configs/learning/$name.toml" --seed "$s" --threads "$THREADS" --out "$out/$name-$s" 2>/dev/null
    m=$(build/tpg eval "$out/$name-$s/champion.json" --episodes 100 --json | /usr/bin/python3 -c "import json,sys; print(json.load(sys.stdin)['mean'])")
    means+=("$(printf '%.1f' "$m")")
    if /usr/bin/python3 -c "import sys; sys.exit(0 if $m ${target[$name]} else 1)"; then ok=$((ok + 1)); fi
  done
  echo "$name: target mean ${target[$name]}: $ok/$K seeds succeed; means: ${means[*]}"
done
