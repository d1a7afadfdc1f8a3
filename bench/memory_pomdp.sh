#!/usr/bin/env bash
# Does memory help where it should? (issue 13; not a test.) On the partially observable
# CartPoleNoVel-v1 (TPGd) and PendulumNoVel-v1 (TPGr), seeds 1..K of four conditions on top of
# configs/memory/*_novel_base.toml:
#   none        registers = "decision": no state between decisions
#   registers   registers = "episode": persistent registers (zeroed at each episode start)
#   memory-ep   registers = "decision", ops = "memory", memory_scope = "episode"
#   memory-pop  registers = "decision", ops = "memory", memory_scope = "population" (the thesis)
# Each champion is evaluated on 100 held-out episodes (seeds 0..99); prints the mean per seed and
# the mean over seeds. Usage: bench/memory_pomdp.sh [K=5] [THREADS=2] [G]   (build first)
set -euo pipefail
cd "$(dirname "$0")/.."
K=${1:-5}
THREADS=${2:-2}
G=${3:-}
TPG=${TPG:-build/tpg}  # the binary (a copy keeps a long run safe from rebuilds)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
declare -A extra=(
  [none]=''
  [registers]='registers = "episode"'
  [memory-ep]=$'ops = "memory"\nmemory_scope = "episode"\nmemory_columns = 20'
  [memory-pop]=$'ops = "memory"\nmemory_scope = "population"\nmemory_columns = 20'
)
for task in cartpole pendulum; do
  for cond in none registers memory-ep memory-pop; do
    cfg="$out/$task-$cond.toml"
    sed '/^registers = /d' "configs/memory/${task}_novel_base.toml" > "$cfg"
    if [ "$cond" = registers ]; then echo "${extra[$cond]}" >> "$cfg"; else echo 'registers = "decision"' >> "$cfg"; fi
    [ "$cond" = memory-ep ] || [ "$cond" = memory-pop ] && echo "${extra[$cond]}" >> "$cfg"
    [ -n "$G" ] && sed -i "s/^G = .*/G = $G/" "$cfg"
    means=()
    for s in $(seq 1 "$K"); do
      "$TPG" train "$cfg" --seed "$s" --threads "$THREADS" --out "$out/$task-$cond-$s" > /dev/null 2>&1
      m=$("$TPG" eval "$out/$task-$cond-$s/champion.json" --episodes 100 --json |
        /usr/bin/python3 -c "import json,sys; print(json.load(sys.stdin)['mean'])")
      means+=("$(printf '%.1f' "$m")")
    done
    avg=$(printf '%s\n' "${means[@]}" | /usr/bin/python3 -c "import sys; v=[float(x) for x in sys.stdin]; print(f'{sum(v)/len(v):.1f}')")
    echo "$task $cond: mean over $K seeds $avg; per seed: ${means[*]}"
  done
done
