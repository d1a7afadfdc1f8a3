#!/usr/bin/env bash
# Figure 6.13: renders of each run's selected champion (thesis 6.4.2), from `tpg analyze` output.
#   scripts/study_renders.sh ANALYSIS_DIR [TPG_BINARY]
# Plays each selected champion (BipedalWalker runs) on the first selection seed with
# `tpg play ENV --policy FILE --render ANALYSIS_DIR/renders/RUN` (frames, strip.png, episode.gif).
set -euo pipefail
dir=${1:?usage: scripts/study_renders.sh ANALYSIS_DIR [TPG_BINARY]}
tpg=${2:-build/tpg}
[ -f "$dir/runs.json" ] || { echo "study_renders: $dir/runs.json not found (run tpg analyze first)" >&2; exit 2; }
[ -x "$tpg" ] || { echo "study_renders: $tpg is not an executable tpg binary" >&2; exit 2; }
/usr/bin/python3 - "$dir/runs.json" <<'PY' |
import json, sys
for r in json.load(open(sys.argv[1]))["runs"]:
    if r["env"].startswith("BipedalWalker"):
        print("\t".join([r["name"], r["env"], r["selected"]["file"], str(r["protocol"]["select_seed"])]))
PY
while IFS=$'\t' read -r name env file seed; do
  echo "rendering $name: $file on $env seed $seed" >&2
  "$tpg" play "$env" --policy "$file" --episodes 1 --seed "$seed" --render "$dir/renders/$name"
done
