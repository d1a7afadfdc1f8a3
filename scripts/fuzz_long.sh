#!/usr/bin/env bash
# The long fuzzing run (outside CI, docs/robustness.md): fuzzes each reader until it has had a CPU
# budget (user + system time of the fuzzer, measured by /usr/bin/time, not wall time, so it can run at
# low priority beside other work), in chunks that continue from a persistent scratch corpus.
#   scripts/fuzz_long.sh [READER...]        readers: config agent wad (default: all three, in parallel)
#   TPG_FUZZ_CPU_MINUTES=60 (default)       the CPU budget per reader
#   TPG_FUZZ_CHUNK_SECONDS=300 (default)    wall time of one chunk; each chunk uses the next -seed
# Scratch corpora and logs: build-fuzz/long/<reader>/; per-chunk figures: build-fuzz/long/<reader>/chunks.tsv
# (seed, wall s, CPU s, executions, cov, ft, peak RSS MB); a finding stops that reader and fails.
set -euo pipefail
cd "$(dirname "$0")/.."
budget_s=$(( ${TPG_FUZZ_CPU_MINUTES:-60} * 60 ))
chunk_s=${TPG_FUZZ_CHUNK_SECONDS:-300}
readers=("$@")
[ ${#readers[@]} -gt 0 ] || readers=(config agent wad)
for r in "${readers[@]}"; do
  case "$r" in config|agent|wad) ;; *) echo "fuzz_long.sh: unknown reader '$r' (expected config, agent or wad)" >&2; exit 2;; esac
done
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTPG_FUZZ=ON \
  -DTPG_BUILD_TESTS=OFF -DTPG_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target fuzz_config fuzz_agent fuzz_wad

fuzz_one() {
  local reader=$1 dir=build-fuzz/long/$1
  mkdir -p "$dir/corpus" "$dir/findings"
  [ -f "$dir/chunks.tsv" ] || printf 'seed\twall_s\tcpu_s\texecutions\tcov\tft\tpeak_rss_mb\n' > "$dir/chunks.tsv"
  local spent seed
  while :; do
    spent=$(awk -F'\t' 'NR > 1 { s += $3 } END { printf "%d", s }' "$dir/chunks.tsv")
    [ "$spent" -lt "$budget_s" ] || break
    seed=$(( $(wc -l < "$dir/chunks.tsv") + 100 ))
    local start rc=0
    start=$(date +%s)
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      /usr/bin/time -f '%U %S' -o "$dir/time.txt" \
      build-fuzz/fuzz/fuzz_$reader -seed="$seed" -max_total_time="$chunk_s" -max_len=65536 -timeout=10 \
      -rss_limit_mb=2048 -artifact_prefix="$dir/findings/" -print_final_stats=1 \
      "$dir/corpus" "fuzz/corpus/$reader" > "$dir/log-$seed.txt" 2>&1 || rc=$?
    local wall=$(( $(date +%s) - start ))
    local cpu execs cov ft rss
    cpu=$(awk 'END { printf "%.1f", $1 + $2 }' "$dir/time.txt")
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$dir/log-$seed.txt" | grep -o '[0-9]*$' || echo 0)
    cov=$(grep -oE 'cov: [0-9]+' "$dir/log-$seed.txt" | tail -1 | grep -o '[0-9]*' || echo 0)
    ft=$(grep -oE 'ft: [0-9]+' "$dir/log-$seed.txt" | tail -1 | grep -o '[0-9]*' || echo 0)
    rss=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "$dir/log-$seed.txt" | grep -o '[0-9]*$' || echo 0)
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$seed" "$wall" "$cpu" "$execs" "$cov" "$ft" "$rss" >> "$dir/chunks.tsv"
    if [ "$rc" -ne 0 ]; then
      tail -n 40 "$dir/log-$seed.txt" >&2
      echo "fuzz_$reader: finding (exit $rc) in chunk -seed=$seed, see $dir/findings/" >&2
      return 1
    fi
  done
  awk -F'\t' -v r="$reader" 'NR > 1 { c += $3; e += $4; n++; cov = $5; ft = $6; if ($7 > m) m = $7 }
    END { printf "fuzz_%s: %d chunks, %.1f CPU-min, %d executions, cov %d ft %d, peak RSS %d MB, no finding\n", r, n, c / 60, e, cov, ft, m }' "$dir/chunks.tsv"
}

pids=()
for r in "${readers[@]}"; do
  fuzz_one "$r" & pids+=($!)
done
status=0
for p in "${pids[@]}"; do wait "$p" || status=1; done
exit $status
