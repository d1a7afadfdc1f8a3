#!/usr/bin/python3
"""Eq. 4.2 as min-max against the ratio (issue 35 item 2): two `tpg generalize` folders of the same
protocol but for curriculum_norm, compared per run type, seed and task on the held-out mean of each
run's agents (scores.csv), and on how often a training window's worst F fell below -1 (log.csv
fit_min of the runs named in generalization.json; under min-max F is in [0, 1]).
    /usr/bin/python3 scripts/vizdoom_norm_compare.py MINMAX_GEN RATIO_GEN [--out FILE.md]
"""

import argparse
import csv
import json
import os
import statistics
from collections import defaultdict


def agent_means(gen):
    """(type, seed, env) -> mean over the run's agents of their held-out means."""
    per = defaultdict(list)
    with open(os.path.join(gen, "scores.csv")) as f:
        for r in csv.DictReader(f):
            per[(r["type"], int(r["seed"]), r["env"])].append(float(r["mean"]))
    return {k: statistics.mean(v) for k, v in per.items()}


def windows_below(gen, bound=-1.0):
    """(type, seed) -> (generations whose fit_min < bound, generations)."""
    with open(os.path.join(gen, "generalization.json")) as f:
        runs = json.load(f)["runs"]
    out = {}
    for r in runs:
        with open(os.path.join(r["dir"], "log.csv")) as f:
            rows = list(csv.DictReader(l for l in f if not l.startswith("#")))
        out[(r["type"], int(r["seed"]))] = (sum(float(x["fit_min"]) < bound for x in rows), len(rows))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("minmax")
    ap.add_argument("ratio")
    ap.add_argument("--out")
    a = ap.parse_args()
    mm, ra = agent_means(a.minmax), agent_means(a.ratio)
    wm, wr = windows_below(a.minmax), windows_below(a.ratio)
    keys = sorted(set(mm) & set(ra))
    envs = sorted({k[2] for k in keys})
    short = {e: e.replace("Vizdoom", "").replace("-v0", "") for e in envs}
    lines = ["| type | seed | " + " | ".join(f"{short[e]}: minmax / ratio" for e in envs) +
             " | generations with a window's F < -1: minmax / ratio |",
             "|---|---|" + "---|" * len(envs) + "---|"]
    wins = defaultdict(lambda: [0, 0])
    for t, s in sorted({(k[0], k[1]) for k in keys}):
        cells = []
        for e in envs:
            x, y = mm.get((t, s, e)), ra.get((t, s, e))
            if x is None or y is None:
                cells.append("–")
                continue
            cells.append(f"{x:.1f} / {y:.1f}")
            wins[(t, e)][0] += x > y
            wins[(t, e)][1] += 1
        bm, br = wm.get((t, s), (0, 0)), wr.get((t, s), (0, 0))
        lines.append(f"| {t} | {s} | " + " | ".join(cells) + f" | {bm[0]} of {bm[1]} / {br[0]} of {br[1]} |")
    lines += ["", "| type | " + " | ".join(f"{short[e]}: seeds where minmax is higher" for e in envs) + " |",
              "|---|" + "---|" * len(envs)]
    for t in sorted({k[0] for k in keys}):
        lines.append(f"| {t} | " + " | ".join(f"{wins[(t, e)][0]} of {wins[(t, e)][1]}" for e in envs) + " |")
    text = "\n".join(lines) + "\n"
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)
    print(text, end="")


if __name__ == "__main__":
    main()
