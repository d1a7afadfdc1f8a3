#!/usr/bin/env python3
"""The main job's per-seed table (docs/results.md, issue 33 item 5) from run folders.

Each RUN is a run folder with its selection (`tpg analyze RUN --out RUN/selection ...`) and the
selected champion's tests `RUN/test_2_3_10.json` and `RUN/test_2_4_1.json` (`tpg eval
RUN/selected.json --episodes 100 --seed 0 --json [--env-param physics=2.4.1]`; for a snapshot, the
selected top agent). Whether the population restarted comes from the run's train log: RUN/train.log,
RUN/main_job.log, RUN.train.log, or for a snapshot (RUN/snapshots/steps_S) the whole run's
<run>.train.log, counting restarts up to the snapshot's last generation. Prints one markdown row per
run and the medians. With --against RUN..., the second arm's runs are paired with the first's by
seed: how many pairs each arm wins on the test mean, and the exact two-sided sign test over them.
    scripts/main_job_table.py RUN... [--against RUN...]
"""
import json
import math
import os
import re
import statistics
import sys


def last_generation(run):
    rows = [l for l in open(os.path.join(run, "log.csv")) if not l.startswith("#")]
    return len(rows) - 1, int(rows[-1].split(",")[0])


def restarts(run, upto):
    run = os.path.normpath(run)
    candidates = [os.path.join(run, "train.log"), os.path.join(run, "main_job.log"), run + ".train.log"]
    parts = run.split(os.sep)
    if len(parts) >= 3 and parts[-2] == "snapshots":
        candidates.append(os.sep.join(parts[:-2]) + ".train.log")
    for path in candidates:
        if os.path.isfile(path):
            n = 0
            for line in open(path):
                m = re.match(r"population restarted after generation (\d+):", line)
                if m and int(m.group(1)) <= upto:
                    n += 1
            return str(n)
    return "?"


def table(runs):
    rows = []
    for run in runs:
        a = json.load(open(os.path.join(run, "test_2_3_10.json")))
        b = json.load(open(os.path.join(run, "test_2_4_1.json")))
        seed = json.load(open(os.path.join(run, "selection", "runs.json")))["runs"][0]["seed"]
        gens, last = last_generation(run)
        rows.append((seed, a, b, restarts(run, last), gens))
    print("| seed | generations | test mean (median, SD) | falls | under \"2.4.1\" (falls) | restarts | hull | m |")
    print("|---|---|---|---|---|---|---|---|")
    for seed, a, b, r, gens in rows:
        g = a["gait_mean"]
        print(f"| {seed} | {gens} | {a['mean']:.1f} ({a['median']:.1f}, {a['std']:.1f}) | {g['falls']} | "
              f"{b['mean']:.1f} ({b['gait_mean']['falls']}) | {r} | {g['hull_height']:.2f} | {g['distance']:.1f} |")
    if rows:
        med = lambda xs: statistics.median(xs)
        print(f"\nmedian test mean {med([a['mean'] for _, a, _, _, _ in rows]):.1f}, "
              f"mean {statistics.mean([a['mean'] for _, a, _, _, _ in rows]):.1f}, "
              f"median falls {med([a['gait_mean']['falls'] for _, a, _, _, _ in rows]):.1f}, "
              f"median under \"2.4.1\" {med([b['mean'] for _, _, b, _, _ in rows]):.1f} ({len(rows)} runs)")
    return {seed: a["mean"] for seed, a, _, _, _ in rows}


def sign_test(first, second):
    """Pairs by seed; ties count for neither arm. Exact binomial, two-sided."""
    seeds = sorted(set(first) & set(second))
    wins = sum(first[s] > second[s] for s in seeds)
    losses = sum(first[s] < second[s] for s in seeds)
    n, k = wins + losses, min(wins, losses)
    p = min(1.0, 2 * sum(math.comb(n, i) for i in range(k + 1)) / 2**n) if n else 1.0
    print(f"\n{len(seeds)} seed pairs: the first arm's test mean is higher in {wins}, the second's in {losses}; "
          f"sign test p = {p:.2f} (two-sided)")


def main(args):
    first, second = (args[:args.index("--against")], args[args.index("--against") + 1:]) if "--against" in args \
        else (args, [])
    a = table(first)
    if second:
        print()
        sign_test(a, table(second))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
