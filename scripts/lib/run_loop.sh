# The step every study loop takes for one run (sourced by scripts/run_quick_study.sh and
# scripts/run_vizdoom_study.sh): a finished run is skipped, an interrupted one resumed from its
# checkpoint, any other trained fresh; then OUT/done records the wall time, threads and host.
#   train_run TPG_BINARY THREADS CONFIG OUT SEED [AFTER...]
# AFTER, when given, is a command run with OUT appended once OUT/done is written (the vizdoom study
# packs its agents there).
train_run() {
  local tpg=$1 threads=$2 config=$3 out=$4 seed=$5
  shift 5
  if [ -f "$out/done" ]; then echo "done: $out"; return 0; fi
  local start
  start=$(date +%s)
  if [ -f "$out/checkpoint.json" ]; then
    "$tpg" train --resume "$out" --threads "$threads"
  else
    rm -rf "$out"
    "$tpg" train "$config" --out "$out" --seed "$seed" --threads "$threads"
  fi
  echo "$(( $(date +%s) - start )) s wall on $threads threads ($(uname -n))" > "$out/done"
  if [ $# -gt 0 ]; then "$@" "$out"; fi
  echo "finished $out in $(cat "$out/done")"
}
