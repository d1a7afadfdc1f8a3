#!/usr/bin/env bash
# One scripted episode of each ViZDoom scenario rendered to OUT/<scenario>/ (frame PNGs, sheet.png,
# episode.gif). Uses Freedoom's art when Debian's freedoom is installed; TPG_FREEDOOM_WAD=none forces
# the built-in flat colours (those frames may be committed; Freedoom-art frames may not).
#   scripts/vizdoom_renders.sh [TPG_BINARY] [OUT] [SEED]
set -euo pipefail
cd "$(dirname "$0")/.."
tpg=${1:-build/tpg}
out=${2:-runs/vizdoom_renders}
seed=${3:-3}
for s in Basic DefendCenter DefendLine HealthGathering TakeCover; do
  "$tpg" play "Vizdoom$s-v0" --policy scripted --episodes 1 --seed "$seed" --render "$out/$s" | sed -n 2p |
    sed "s/^/Vizdoom$s-v0 seed $seed: return /; s/mean *//"
done
