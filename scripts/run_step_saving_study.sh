#!/usr/bin/env bash
# Issue 19 part 2: the quick BipedalWalker study (docs/results.md: four run types, seeds 1..5) with one
# step-saving option, to measure the steps it saves and what it does to the champions' test scores
# (docs/benchmarks.md section 14). VARIANT is one of
#   off          the quick configs unchanged but for no_progress_steps = 1000000, a rule that cannot fire
#                within 1600 frames: the committed runs exactly, with the env_steps column logged
#   no_progress  no_progress_steps = 100, no_progress_distance = 0.5
#   racing       racing_episodes = 1 (of e = 3)
#   shared       share_episodes = true: exact, so the committed runs again but for env_steps (the
#                steps simulated; docs/benchmarks.md section 17)
# Runs land in results/step_saving/VARIANT/runs/<type>_seed<S>/; an interrupted run resumes, a
# finished one is skipped (the loop is scripts/run_quick_study.sh's). THREADS defaults to all cores
# (results do not depend on it).
#   scripts/run_step_saving_study.sh VARIANT [TPG_BINARY] [SEEDS...]
set -euo pipefail
cd "$(dirname "$0")/.."
variant=${1:?usage: run_step_saving_study.sh off|no_progress|racing|shared [TPG_BINARY] [SEEDS...]}
shift
tpg=${1:-build/tpg}
shift || true
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3 4 5)
threads=${THREADS:-$(nproc)}
case "$variant" in
  off) keys=$'no_progress_steps = 1000000\n' ;;
  no_progress) keys=$'no_progress_steps = 100\nno_progress_distance = 0.5\n' ;;
  racing) keys=$'racing_episodes = 1\n' ;;
  shared) keys=$'share_episodes = true\n' ;;
  *) echo "unknown variant '$variant'; expected off, no_progress, racing or shared" >&2; exit 2 ;;
esac
root=results/step_saving/$variant
mkdir -p "$root/configs"
for kind in gp sbbr tpgr tpgr-sbbr; do
  # The keys go before any table of the quick config (they have none; checked here).
  if grep -q '^\[' "configs/bipedal/${kind}_quick.toml"; then echo "configs/bipedal/${kind}_quick.toml has a table" >&2; exit 1; fi
  { cat "configs/bipedal/${kind}_quick.toml"; printf '\n# issue 19, variant %s\n%s' "$variant" "$keys"; } > "$root/configs/${kind}.toml"
done
CONFIGS="$root/configs/%s.toml" RUNS="$root/runs" THREADS=$threads scripts/run_quick_study.sh "$tpg" "${seeds[@]}"
