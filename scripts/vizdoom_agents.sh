#!/usr/bin/env bash
# The chapter 5 runs' agents are committed as RUN/agents.tar.xz (champion.json, top/ and, where the run
# has it, checkpoint.json with the final population): a run's 20
# top agents are 70-100 MB of JSON that share most of their teams, and xz makes them 0.3-0.9 MB.
#   scripts/vizdoom_agents.sh unpack [RUN_DIR...]   # before tpg generalize / eval / play on them
#   scripts/vizdoom_agents.sh pack [RUN_DIR...]     # after training (scripts/run_vizdoom_study.sh does it)
# Without RUN_DIR: every folder under results/vizdoom/runs/. The archive is byte-reproducible (sorted
# names, fixed owner and time), so packing the same agents again changes nothing.
set -euo pipefail
cd "$(dirname "$0")/.."
cmd=${1:?usage: scripts/vizdoom_agents.sh pack|unpack [RUN_DIR...]}
shift
dirs=("$@")
[ ${#dirs[@]} -gt 0 ] || dirs=(results/vizdoom/runs/*/)
for d in "${dirs[@]}"; do
  d=${d%/}
  case $cmd in
    pack)
      [ -f "$d/champion.json" ] || { echo "$d: no champion.json to pack" >&2; exit 1; }
      # The final population too where the run kept it (checkpoint.json: `tpg generalize --candidates
      # every-task` ranks it on every task).
      files=(champion.json top)
      [ -f "$d/checkpoint.json" ] && files+=(checkpoint.json)
      tar --sort=name --owner=0 --group=0 --numeric-owner --mtime=@0 -C "$d" -cf - "${files[@]}" |
        xz -6 -T1 > "$d/agents.tar.xz.tmp"
      mv "$d/agents.tar.xz.tmp" "$d/agents.tar.xz"
      echo "packed $d/agents.tar.xz ($(du -h "$d/agents.tar.xz" | cut -f1))";;
    unpack)
      [ -f "$d/agents.tar.xz" ] || { echo "$d: no agents.tar.xz" >&2; exit 1; }
      tar -xJf "$d/agents.tar.xz" -C "$d"
      echo "unpacked $d ($(tar -tJf "$d/agents.tar.xz" | grep -v '^top/.' | tr '\n' ' '))";;
    *) echo "unknown command '$cmd': expected pack or unpack" >&2; exit 2;;
  esac
done
