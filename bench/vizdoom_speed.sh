#!/usr/bin/env bash
# Speed of the chapter 5 study (issue 15 item 3; not a test): where a ViZDoom generation's time goes
# (render / game / agent / memory / evolution, bench_thesis_scale's split) and a projection of a full
# Table 5.1 run (9,000 generations). Two measurements, each over 25 generations = one full curriculum
# cycle (5 tasks x tau 5):
#   evolved:  the quick TPGr run of seed 1 (configs/vizdoom/tpgr_quick.toml, 100 generations, trained
#             here first), continued for 25 generations: an evolved population (N 40, e 3);
#   thesis:   configs/vizdoom/tpgr_thesis.toml (N 120, e 5) from its initial population.
# Usage: bench/vizdoom_speed.sh [THREADS=2] [OUT=results/vizdoom/bench]   (build first; quiet machine)
set -euo pipefail
cd "$(dirname "$0")/.."
THREADS=${1:-2}
OUT=${2:-results/vizdoom/bench}
TPG=${TPG:-build/tpg}
BENCH=${BENCH:-build/bench/bench_thesis_scale}
mkdir -p "$OUT"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
start=$(date +%s)
"$TPG" train configs/vizdoom/tpgr_quick.toml --out "$work/quick" --seed 1 --threads "$THREADS" 2> /dev/null
echo "# quick TPGr seed 1 trained in $(( $(date +%s) - start )) s wall with $THREADS threads"
# Each measured twice, with sparse observations (the default since issue 34: each step of a decision
# draws the pixels it reads, frames on demand) and with --full-frames (every pixel), one after the other.
# The wall times are taken without the time split (--no-profile: its clock reads cost about a tenth
# of a generation), the split in a second, profiled run of the same generations.
for frames in full sparse; do
  flag=(); suffix=""
  if [ "$frames" = full ]; then flag=(--full-frames); suffix=_full; fi
  for prof in wall split; do
    pflag=(); psuffix=""
    if [ "$prof" = wall ]; then pflag=(--no-profile); psuffix=_wall; fi
    "$BENCH" - --resume "$work/quick" --generations 25 --threads "$THREADS" "${flag[@]}" "${pflag[@]}" \
      --json "$OUT/speed_evolved$suffix$psuffix.json" | tee "$OUT/speed_evolved$suffix$psuffix.txt"
    "$BENCH" configs/vizdoom/tpgr_thesis.toml --generations 25 --threads "$THREADS" "${flag[@]}" "${pflag[@]}" \
      --json "$OUT/speed_thesis$suffix$psuffix.json" | tee "$OUT/speed_thesis$suffix$psuffix.txt"
  done
done
# The projection: mean wall seconds per generation x 9,000; the evolved population's generation
# scaled by Table 5.1's episodes per generation over the quick run's (120 x 5 / (40 x 3) = 5).
/usr/bin/python3 - "$OUT" <<'PY' | tee "$OUT/speed_projection.txt"
import json, sys, os
out = sys.argv[1]
for name, scale in (("evolved", 120 * 5 / (40 * 3)), ("thesis", 1.0)):
    walls = {}
    for suffix, label in (("_full", "full frames"), ("", "sparse")):
        d = json.load(open(os.path.join(out, f"speed_{name}{suffix}.json")))
        g = d["generations"]
        gw = json.load(open(os.path.join(out, f"speed_{name}{suffix}_wall.json")))["generations"]
        wall = walls[suffix] = sum(r["wall_s"] for r in gw) / len(gw)
        cpu = sum(r["cpu_s"] for r in g)
        steps = sum(r["steps"] for r in g)
        parts = {k: sum(r.get(k, 0.0) for r in g) / cpu * 100
                 for k in ("render_s", "fill_s", "env_s", "agent_s", "memory_s", "evolution_s")}
        # render_s: the renderer inside env steps; fill_s: pixels drawn on demand inside decisions.
        game = parts["env_s"] - parts["render_s"]
        parts["agent_s"] -= parts["fill_s"]
        parts["render_s"] += parts["fill_s"]
        print(f"{name}, {label}: N {d['N']} e {d['e']}, {len(g)} generations, {wall:.2f} s wall per generation unprofiled "
              f"({d['threads']} threads), {cpu / steps * 1e6:.1f} us CPU per step; CPU shares: render "
              f"{parts['render_s']:.1f} %, game {game:.1f} %, agent {parts['agent_s'] - parts['memory_s']:.1f} %, "
              f"memory {parts['memory_s']:.1f} %, evolution {parts['evolution_s']:.1f} %; Table 5.1 run "
              f"(9,000 generations) projected at {wall * scale * 9000 / 3600:.1f} h")
    print(f"{name}: generation {walls['_full'] / walls['']:.2f}x faster with sparse observations")
PY
