#!/usr/bin/env bash
# The main job: install, build, train TPGr on Pendulum-v1 (seconds on 2 cores), evaluate the
# champion on 100 held-out seeds and draw its graph. (The BipedalWalker issue will make this a short
# TPGr training on BipedalWalker-v3 with a rendered episode.)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
out=${1:-runs/main}
rm -rf "$out"
build/tpg train configs/learning/pendulum_tpgr.toml --out "$out" --generations 300
build/tpg eval "$out/champion.json" --episodes 100 --seed 0
build/tpg inspect "$out/champion.json" --dot "$out/champion.dot"
dot -Tpng "$out/champion.dot" -o "$out/champion.png"
echo "champion: $out/champion.json, drawing: $out/champion.png"
