#!/usr/bin/env bash
# Renders of the chapter 5 study: each run's generalist (GEN_DIR/selected.md, written by
# scripts/vizdoom_report.py) playing one episode of each task, into GEN_DIR/renders/<run>/<task>/
# (frame PNGs, sheet.png, episode.gif). The agents saw Freedoom's art in training, so they are
# rendered with it (Debian's freedoom); such frames are not committed (docs/vizdoom.md).
#   scripts/vizdoom_study_renders.sh GEN_DIR [TPG_BINARY]
set -euo pipefail
cd "$(dirname "$0")/.."
gen=${1:?usage: scripts/vizdoom_study_renders.sh GEN_DIR [TPG_BINARY]}
tpg=${2:-build/tpg}
[ -f "$gen/render_commands.sh" ] || { echo "$gen/render_commands.sh: not found (run scripts/vizdoom_report.py $gen first)" >&2; exit 1; }
# Agents committed packed (scripts/vizdoom_agents.sh) are unpacked first.
for agent in $(grep -o -- '--policy [^ ]*' "$gen/render_commands.sh" | cut -d' ' -f2 | sort -u); do
  run=$(dirname "$(dirname "$agent")")
  [ -f "$agent" ] || scripts/vizdoom_agents.sh unpack "$run"
done
sed "s|^build/tpg |$tpg |" "$gen/render_commands.sh" | sh
