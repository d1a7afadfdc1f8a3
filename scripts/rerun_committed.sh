#!/bin/bash
# Reruns one committed run of each kind with the current build, from the run's own config.toml (every
# key resolved, its seed and physics included, so a later change of a default does not change the
# run), and compares what it writes with the committed files byte for byte, apart from code_version
# fields and log.csv's wall_s / cpu_s columns: the check a change meant to leave behaviour alone must
# pass (issue 32). About 25 minutes on 2 cores.
#   scripts/rerun_committed.sh [WORK_DIR] [KIND...]
# KIND: gp sbbr tpgr tpgr-sbbr (BipedalWalker quick, seed 1), vizdoom (chapter 5 TPGd quick, seed 1),
# main (the main job's default seed, with its selection). Default: all. Exit status 1 on any difference.
set -u
cd "$(dirname "$0")/.."
work=${1:-/tmp/tpg_rerun}
shift || true
kinds=("$@")
[ ${#kinds[@]} -eq 0 ] && kinds=(gp sbbr tpgr tpgr-sbbr vizdoom main)
mkdir -p "$work"
tpg="$work/tpg"
cp build/tpg "$tpg"  # a copy: rebuilding while this runs does not change the binary under test
status=0

strip_cv() { sed -E 's/"code_version": *"[^"]*"/"code_version": X/g' "$1"; }
# What the rerun writes that the committed files predate ($recorded, a sed script: the vizdoom run's
# sim = "1" in config.toml, and in the config_toml and env.params of every agent file).
recorded=''
unrecorded() { sed -e "$recorded" "$1"; }
# compare NEW REF [SKIP_REGEX]: every file of REF must be in NEW with the same bytes (see above).
compare() {
  local new=$1 ref=$2 skip=${3:-^$} f bad=0
  for f in $(cd "$ref" && find . -type f ! -name done | sort); do
    [[ $f =~ $skip ]] && continue
    if [ ! -f "$new/$f" ]; then echo "  MISSING $f"; bad=1; continue; fi
    case $f in
      ./log.csv) cmp -s <(cut -d, -f1,4- "$new/$f") <(cut -d, -f1,4- "$ref/$f") || { echo "  DIFF $f"; bad=1; } ;;
      *.json) cmp -s <(strip_cv "$new/$f" | sed -e "$recorded") <(strip_cv "$ref/$f") || { echo "  DIFF $f"; bad=1; } ;;
      *) cmp -s <(unrecorded "$new/$f") "$ref/$f" || { echo "  DIFF $f"; bad=1; } ;;
    esac
  done
  [ $bad -eq 0 ] && echo "  same: $(cd "$ref" && find . -type f ! -name done | grep -cvE "$skip") files" || status=1
}
train() {  # name config
  rm -rf "${work:?}/$1"
  local t0
  t0=$(date +%s)
  "$tpg" train "$2" --out "$work/$1" --threads 2 > "$work/$1.train.log" 2>&1 || {
    echo "  train failed: $work/$1.train.log"; status=1; }
  echo "== $1: $(($(date +%s) - t0)) s"
}

for kind in "${kinds[@]}"; do
  case $kind in
    gp | sbbr | tpgr | tpgr-sbbr)
      train "$kind" "results/bipedal/runs/${kind}_seed1/config.toml"
      compare "$work/$kind" "results/bipedal/runs/${kind}_seed1" ;;
    vizdoom)
      # The run was made under the ViZDoom simulator "1" (docs/vizdoom.md, "Versions"), before its
      # config.toml recorded the parameter; a config without it now gets "2".
      sed 's/^\[tasks.env_params\]$/[tasks.env_params]\nsim = "1"/' results/vizdoom/runs/tpgd_seed1/config.toml \
        > "$work/vizdoom_config.toml"
      train vizdoom "$work/vizdoom_config.toml"
      recorded='/^sim = "1"$/d; s/sim = \\"1\\"\\n//g; /^ *"sim": "1",$/d'
      ref="$work/vizdoom_ref"  # the committed run keeps its top agents packed
      rm -rf "$ref" && mkdir -p "$ref" && cp -r results/vizdoom/runs/tpgd_seed1/. "$ref/"
      tar -xJf "$ref/agents.tar.xz" -C "$ref" && rm "$ref/agents.tar.xz"
      compare "$work/vizdoom" "$ref"
      recorded='' ;;
    main)
      train main results/main_job/seed1/config.toml
      # scripts/main_job.sh's selection; runs.csv / runs.json name the run's folder, which differs.
      "$tpg" analyze "$work/main" --out "$work/main/selection" --select-seed 1000 --test-seed 0 --episodes 100 \
        > "$work/main.analyze.log" 2>&1 || { echo "  analyze failed"; status=1; }
      selected=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["runs"][0]["selected"]["file"])' \
        "$work/main/selection/runs.json")
      cp "$selected" "$work/main/selected.json"
      # The test under both physics, as docs/results.md made the committed test_*.json.
      "$tpg" eval "$work/main/selected.json" --episodes 100 --seed 0 --json > "$work/main/test_2_3_10.json"
      "$tpg" eval "$work/main/selected.json" --episodes 100 --seed 0 --json --env-param physics=2.4.1 \
        > "$work/main/test_2_4_1.json" 2> /dev/null
      # runs.csv / runs.json / analysis.json name the run's folder, which differs (compared without
      # it below); main_job.log is scripts/main_job.sh's output, not a file the run writes.
      compare "$work/main" results/main_job/seed1 '^\./(selection/runs\.(csv|json)|selection/main/analysis\.json|main_job\.log)$'
      paths() { strip_cv "$1" | sed -E 's#"(run_dir|file)": *"[^"]*"#"\1": X#g'; }
      cmp -s <(paths "$work/main/selection/main/analysis.json") <(paths results/main_job/seed1/selection/main/analysis.json) &&
        echo "  same: selection/main/analysis.json apart from run_dir and file" || { echo "  DIFF selection/main/analysis.json"; status=1; }
      cols() { cut -d, -f1,3-10,12- "$1"; }  # all but run_dir and selected_file
      cmp -s <(cols "$work/main/selection/runs.csv") <(cols results/main_job/seed1/selection/runs.csv) &&
        echo "  same: selection/runs.csv apart from run_dir and selected_file" || { echo "  DIFF selection/runs.csv"; status=1; } ;;
    *) echo "unknown kind '$kind'; expected gp, sbbr, tpgr, tpgr-sbbr, vizdoom or main" >&2; exit 2 ;;
  esac
done
[ $status -eq 0 ] && echo "ALL SAME" || echo "DIFFERENCES (above)"
exit $status
