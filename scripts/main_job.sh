#!/usr/bin/env bash
# The main job: install, build, train TPGr on BipedalWalker-v3 with a short budget (a few minutes on
# 2 cores; configs/bipedal/main_tpgr.toml), evaluate the champion on 100 held-out seeds, render one
# of its episodes (frames, strip.png, episode.gif) and draw its graph.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
out=${1:-runs/main}
rm -rf "$out"
build/tpg train configs/bipedal/main_tpgr.toml --out "$out"
build/tpg eval "$out/champion.json" --episodes 100 --seed 0
build/tpg play BipedalWalker-v3 --policy "$out/champion.json" --episodes 1 --seed 0 --render "$out/render"
build/tpg inspect "$out/champion.json" --dot "$out/champion.dot"
dot -Tpng "$out/champion.dot" -o "$out/champion.png"
echo "champion: $out/champion.json; render: $out/render/ (strip.png, episode.gif); graph: $out/champion.png"
