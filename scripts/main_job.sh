#!/usr/bin/env bash
# The main job: install, build, train TPGr on BipedalWalker-v3 (configs/bipedal/main_tpgr.toml: 15 M
# environment steps, about 5 minutes on 2 cores), select the champion among the run's top 5 agents
# on 100 held-out episodes (seeds 1000..1099; thesis 6.4.2), score it on 100 other held-out seeds
# (0..99), render one of its episodes (frames, strip.png, episode.gif), draw its graph and write
# the run's report (report.html).
#   scripts/main_job.sh [OUT] [SEED]     (default runs/main, the config's seed 1)
set -euo pipefail
cd "$(dirname "$0")/.."
stage() { echo; echo "== main job: $* ($(date +%H:%M:%S))"; }
stage "installing the Debian packages it needs (scripts/setup.sh)"
scripts/setup.sh
stage "building the tpg command and the Python module (scripts/build.sh main; about 3 minutes on 2 cores the first time)"
scripts/build.sh main
out=${1:-runs/main}
seed=${2:-}
if [ -e "$out" ]; then echo "main_job: replacing $out (the output of an earlier run)"; fi
rm -rf "$out"
stage "training TPGr on BipedalWalker-v3 (configs/bipedal/main_tpgr.toml: 15 M steps, about 5 minutes on 2 cores) into $out"
start=$(date +%s)
build/tpg train configs/bipedal/main_tpgr.toml --out "$out" ${seed:+--seed "$seed"}
echo "training: $(( $(date +%s) - start )) s"
# Selection (thesis 6.4.2) on seeds 1000..1099, then the test on seeds 0..99 (disjoint; analyze checks).
stage "selecting the champion among the top 5 on 100 held-out episodes, testing it on 100 others"
build/tpg analyze "$out" --out "$out/selection" --select-seed 1000 --test-seed 0 --episodes 100
selected=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["runs"][0]["selected"]["file"])' \
  "$out/selection/runs.json")
cp "$selected" "$out/selected.json"
echo "selected champion: $selected (copied to $out/selected.json)"
stage "the selected champion on seeds 0..99"
build/tpg eval "$out/selected.json" --episodes 100 --seed 0
stage "rendering its episode on seed 0 and drawing its graph"
build/tpg play BipedalWalker-v3 --policy "$out/selected.json" --episodes 1 --seed 0 --render "$out/render"
build/tpg inspect "$out/selected.json" --dot "$out/champion.dot"
dot -Tpng "$out/champion.dot" -o "$out/champion.png"
stage "writing the run's report (one HTML file: curves, selection and test, graph, episode)"
build/tpg report "$out"
echo "champion: $out/selected.json (training champion: $out/champion.json); render: $out/render/ (strip.png, episode.gif); graph: $out/champion.png; report: $out/report.html"
