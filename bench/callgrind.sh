#!/usr/bin/env bash
# Instruction counts (callgrind "Ir") of a fixed workload: per interpreted instruction and per
# decision. Unlike timings they do not depend on the machine's load, so they show regressions of the
# interpreter and of decide() on noisy machines. Counts depend on the compiler and libm (cos is
# counted inside libm), so compare counts from the same toolchain.
# Usage: bench/callgrind.sh [BUILD_DIR=build]    (build first: scripts/build.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
exe="$build/bench/callgrind_workload"
[ -x "$exe" ] || { echo "missing $exe; build it: cmake --build $build --target callgrind_workload" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

valgrind --tool=callgrind --callgrind-out-file="$out/callgrind.out" "$exe" >"$out/stdout" 2>"$out/stderr" ||
  { cat "$out/stderr" >&2; exit 1; }
value() { awk -v k="$1" '$1 == k { print $2 }' "$out/stdout"; }
insts=$(value interpreter_instructions)
decisions=$(value decisions)
per_decision=$(value instructions_per_decision)

callgrind_annotate --inclusive=yes --threshold=100 "$out/callgrind.out" >"$out/annotate" 2>/dev/null
# Inclusive Ir of one phase function (callgrind_annotate prints "1,234,567 (12.3%) file:function").
ir() {
  local n
  n=$(grep -E "tpg::bench::$1\(" "$out/annotate" | head -1 | awk '{ gsub(",", "", $1); print $1 }')
  [ -n "$n" ] || { echo "phase $1 not found in the callgrind profile" >&2; exit 1; }
  echo "$n"
}
row() { awk -v name="$1" -v ir="$2" -v n="$3" 'BEGIN { printf "%-36s %14d Ir  %9.2f Ir per %s\n", name, ir, ir / n, "'"$4"'" }'; }

echo "callgrind_workload ($(basename "$(readlink -f "$build")")): $insts interpreted instructions per phase, $decisions decisions per phase, $per_decision executed instructions per decision"
row "interpreter, add sub mul div"      "$(ir phase_interpreter_arith)" "$insts" instruction
row "interpreter, pytpg ops"              "$(ir phase_interpreter_pytpg)" "$insts" instruction
row "decide, NullTracer"                 "$(ir phase_decide_null)"       "$decisions" decision
row "decide, no tracer (reference copy)" "$(ir phase_decide_no_tracer)"  "$decisions" decision
row "decide, RecordingTracer"            "$(ir phase_decide_recording)"  "$decisions" decision
row "exported C (tpg export)"            "$(ir phase_decide_exported)"   "$decisions" decision
