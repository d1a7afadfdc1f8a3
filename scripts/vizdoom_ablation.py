#!/usr/bin/python3
"""The memory ablation of the chapter 5 study from `tpg generalize` output.

    /usr/bin/python3 scripts/vizdoom_ablation.py GEN_DIR [--out DIR]

GEN_DIR holds `tpg generalize` output over runs named <arm>_seed<S> (tpgr_seed*: one memory shared
by the population, the study's setting; tpgr_memory_episode_seed*: a private memory per episode;
tpgr_memory_off_seed*: no memory). Writes DIR/ablation.md/.csv (default DIR = GEN_DIR): per arm, the
mean over its runs of each task's mean score over the top agents (raw returns), and the all-task
sum of eq. 5.2-normalised scores with every arm's agents normalised together (eq. 5.3 over the five
tasks), with the per-seed values, and the Wilcoxon signed-rank test over the runs' agents pooled of
each arm against the shared memory (scipy; the seeds pair the arms, so the test also runs on the
per-seed means when there are enough seeds).
"""

import argparse
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vizdoom_report as vr  # noqa: E402

ARMS = [("tpgr", "population (shared)"), ("tpgr_memory_episode", "episode (private)"), ("tpgr_memory_off", "off")]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("gen_dir")
    ap.add_argument("--out")
    args = ap.parse_args(argv)
    out = args.out or args.gen_dir
    doc, tasks, short = vr.load(args.gen_dir)
    scores = vr.read_csv(os.path.join(args.gen_dir, "scores.csv"))
    keys, m, total = vr.agent_table(scores, len(tasks))

    def arm_of(run):
        mt = re.fullmatch(r"(.*)_seed(\d+)", run)
        return (mt.group(1), int(mt.group(2))) if mt else (run, -1)

    order = vr.thesis_order(short)
    body, per_arm = [], {}
    for arm, label in ARMS:
        runs = sorted({k[0] for k in keys if arm_of(k[0])[0] == arm}, key=lambda r: arm_of(r)[1])
        if not runs:
            vr.note(f"no runs of arm {arm}")
            continue
        idx = [i for i, k in enumerate(keys) if k[0] in runs]
        per_seed = {arm_of(r)[1]: float(np.mean([total[i] for i in idx if keys[i][0] == r])) for r in runs}
        per_arm[arm] = (per_seed, total[idx])
        cells = [label, len(runs), len(idx)]
        for g in order:
            cells.append(float(np.mean([np.mean([m[i, g] for i in idx if keys[i][0] == r]) for r in runs])))
        cells.append(float(np.mean(list(per_seed.values()))))
        cells.append(" / ".join(f"{per_seed[s]:.1f}" for s in sorted(per_seed)))
        cells.append(float(total[idx].max()))
        body.append(cells)
    header = ["memory", "runs", "agents"] + [f"{short[g]} mean" for g in order] + \
        ["all-task sum, mean", "per seed", "best agent"]
    notes = ["Task columns: mean return over the top agents of a run, then over the arm's runs (held-out seeds, "
             "as `tpg generalize`). All-task sum: eq. 5.2 over every arm's agents together, summed over the five "
             "tasks (0..500); 'mean' over the arm's agents run by run, then over runs; 'per seed' in seed order."]
    from scipy.stats import mannwhitneyu, wilcoxon
    base = per_arm.get("tpgr")
    for arm, label in ARMS[1:]:
        if base is None or arm not in per_arm:
            continue
        u = mannwhitneyu(per_arm[arm][1], base[1])
        notes.append(f"{label} against population: agents' all-task sums, Mann-Whitney U {u.statistic:.1f}, "
                     f"p = {u.pvalue:.3g} (two-sided)")
        common = sorted(set(per_arm[arm][0]) & set(base[0]))
        if len(common) >= 6:
            w = wilcoxon([per_arm[arm][0][s] for s in common], [base[0][s] for s in common])
            notes.append(f"  per-seed means, Wilcoxon signed-rank p = {w.pvalue:.3g} over {len(common)} seeds")
        else:
            notes.append(f"  ({len(common)} paired seeds: too few for a signed-rank test on the per-seed means)")
    vr.write_table(out, "ablation", header, body, "Memory ablation: TPGr with shared, private or no indexed memory",
                   notes)
    print(open(os.path.join(out, "ablation.md")).read())


if __name__ == "__main__":
    main()
