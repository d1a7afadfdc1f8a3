#!/usr/bin/env bash
# The chapter 5 study's generation against an older build, the same work on the same machine, one
# after the other (issue 34's speed target: "both measured in one run on the same machine"; not a
# test). OLD is a checkout of the older commit built with its own scripts/build.sh (or cmake), e.g.
#   git worktree add /tmp/old 8593a2b && (cd /tmp/old && cmake -S . -B build -DCMAKE_BUILD_TYPE=Release \
#     && cmake --build build -j2 --target tpg)
# Both builds train the old checkout's configs (configs/vizdoom/tpgr_quick.toml and tpgr_thesis.toml,
# which predate the ViZDoom parameter `sim`), the new one with sim = "1" added to every task, so that
# both play the same simulator: the logs are compared (timing columns aside) and must be equal.
# Three measurements, wall seconds of the whole `tpg train` command and the generations' own wall_s
# (log.csv, checkpoints excluded), 2 threads:
#   quick_0-99     the quick TPGr run of seed 1 from its start (N 40, e 3, generations 0-99);
#   quick_100-124  the same run resumed for 25 more generations: an evolved population;
#   thesis_0-24    Table 5.1's config (N 120, e 5), generations 0-24 from its initial population.
# Usage: [REPS=2] bench/vizdoom_speed_against.sh OLD [NEW=.] [OUT=results/vizdoom/bench/against.txt]  (quiet machine)
# Old and new alternate, measurement by measurement, REPS rounds: this VM's speed drifts by up to a
# fifth between minutes, so a ratio is read within a round.
set -euo pipefail
cd "$(dirname "$0")/.."
old=$(cd "$1" && pwd)
new=$(cd "${2:-.}" && pwd)
out=${3:-results/vizdoom/bench/against.txt}
reps=${REPS:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for c in tpgr_quick tpgr_thesis; do
  cp "$old/configs/vizdoom/$c.toml" "$work/$c-old.toml"
  # `sim = "1"` into each task's inline env_params table (the old configs' only form).
  sed 's/^env_params = { \(.*\) }$/env_params = { \1, sim = "1" }/' "$old/configs/vizdoom/$c.toml" > "$work/$c-new.toml"
  grep -q 'sim = "1"' "$work/$c-new.toml" || { echo "no task env_params in $c.toml" >&2; exit 2; }
done
secs() { local s e; s=$(date +%s.%N); "$@" > /dev/null 2>&1; e=$(date +%s.%N); echo "$e - $s" | bc; }
gen_wall() { awk -F, -v from="$2" 'NR > 2 && $1 >= from { w += $2; k++ } END { printf "%.3f s over %d generations (%.3f s each)", w, k, w / k }' "$1"; }
{
  echo "# bench/vizdoom_speed_against.sh: old $(git -C "$old" rev-parse --short HEAD), new $(git -C "$new" rev-parse --short HEAD)$(git -C "$new" diff --quiet || echo -dirty), $(nproc) cores, 2 threads, old and new alternating, $reps rounds"
  for round in $(seq 1 "$reps"); do
    for m in quick quick-r thesis; do
      for v in old new; do
        if [ $v = old ]; then tpg=$old/build/tpg; else tpg=$new/build/tpg; fi
        run=$work/$v-$m-$round
        case $m in
          quick) echo "round $round $v quick_0-99     command $(secs "$tpg" train "$work/tpgr_quick-$v.toml" --out "$run" --seed 1 --threads 2) s; $(gen_wall "$run/log.csv" 0)" ;;
          quick-r) cp -r "$work/$v-quick-$round" "$run"
                   echo "round $round $v quick_100-124  command $(secs "$tpg" train --resume "$run" --generations 125 --threads 2) s; $(gen_wall "$run/log.csv" 100)" ;;
          thesis) echo "round $round $v thesis_0-24    command $(secs "$tpg" train "$work/tpgr_thesis-$v.toml" --out "$run" --seed 1 --generations 25 --threads 2) s; $(gen_wall "$run/log.csv" 0)" ;;
        esac
      done
      if diff <(cut -d, -f1,4- "$work/old-$m-$round/log.csv") <(cut -d, -f1,4- "$work/new-$m-$round/log.csv") > /dev/null; then
        echo "round $round $m: logs equal (timing aside)"
      else
        echo "round $round $m: LOGS DIFFER"
      fi
    done
  done
} | tee "$out"
