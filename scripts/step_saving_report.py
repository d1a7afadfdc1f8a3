#!/usr/bin/env python3
"""Issue 19 part 2: what each step-saving option does to the quick BipedalWalker study.

Reads results/step_saving/<variant>/runs/<type>_seed<S>/log.csv (column env_steps, log schema 4) and
the variant's analysis (results/step_saving/<variant>/study/table_6_2.csv, written by `tpg analyze`
and scripts/study_report.py), and the committed study (results/bipedal/study/table_6_2.csv) for the
scores with every option off. Writes results/step_saving/summary.md and summary.csv.
Standard library; with scipy (Debian's python3-scipy, /usr/bin/python3) it adds a two-sided
Mann-Whitney U test of each variant's test means against off's:
  /usr/bin/python3 scripts/step_saving_report.py [results/step_saving]
"""
import csv
import statistics
import sys
from pathlib import Path

try:
    from scipy.stats import mannwhitneyu
except ImportError:  # the table is made without the p column
    mannwhitneyu = None

TYPES = [("gp", "GP"), ("sbbr", "SBBr"), ("tpgr", "TPGr"), ("tpgr-sbbr", "TPGr+SBBr")]
SEEDS = [1, 2, 3, 4, 5]


def run_steps(run: Path):
    """Total env_steps and wall seconds of a run's log, or None without the column."""
    with open(run / "log.csv") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    header, body = rows[0], rows[1:]
    if "env_steps" not in header:
        return None
    k, w = header.index("env_steps"), header.index("wall_s")
    return sum(int(r[k]) for r in body), sum(float(r[w]) for r in body), len(body)


def test_scores(table: Path):
    """{run folder name: test mean} from a table_6_2.csv."""
    if not table.exists():
        return {}
    with open(table) as f:
        return {r["name"]: float(r["test_mean"]) for r in csv.DictReader(f) if r.get("name")}


def main():
    root = Path(sys.argv[1] if len(sys.argv) > 1 else "results/step_saving")
    # off always has a row: its test scores are the committed study's, its steps those of any
    # finished off runs (results/step_saving/off/runs, the same runs with env_steps logged).
    variants = ["off"] + [v for v in ("no_progress", "racing") if (root / v / "runs").is_dir()]
    baseline_scores = test_scores(Path("results/bipedal/study/table_6_2.csv"))
    steps = {}
    scores = {"off": baseline_scores}
    for v in variants:
        scores.setdefault(v, test_scores(root / v / "study" / "table_6_2.csv"))
        for kind, _ in TYPES:
            for s in SEEDS:
                run = root / v / "runs" / f"{kind}_seed{s}"
                if (run / "done").exists():  # finished runs only
                    steps[(v, kind, s)] = run_steps(run)
    lines = ["# Step-saving options on the quick BipedalWalker study (issue 19 part 2)", "",
             "Made by `python3 scripts/step_saving_report.py` from the runs of "
             "`scripts/run_step_saving_study.sh VARIANT`. Steps: the sum of log.csv's env_steps over a "
             "run's 100 generations (training episodes, SBBr champion replays, the champion's trace, "
             "hitchhiker traces), mean over the seeds that ran. Test: the selected champion's mean "
             "return on seeds 100000..100099 (Table 6.2 protocol), mean over seeds; `off` is the "
             "committed study (results/bipedal/study).", "",
             "| run type | variant | runs | env steps per run (M) | vs off, same seeds | test mean | test means by seed | p (vs off) |",
             "|---|---|---|---|---|---|---|---|"]
    out_rows = []
    for kind, label in TYPES:
        base = [steps.get(("off", kind, s)) for s in SEEDS]
        for v in variants:
            got = [(s, steps.get((v, kind, s))) for s in SEEDS]
            got = [(s, g) for s, g in got if g]
            if not got and v != "off":
                continue
            m = statistics.mean(g[0] for _, g in got) if got else None
            # The ratio compares the seeds that both have (off may have fewer finished runs).
            both = [(g[0], base[s - 1][0]) for s, g in got if base[s - 1]]
            ratio = (f"{sum(a for a, _ in both) / sum(b for _, b in both):.3f} (seeds "
                     f"{', '.join(str(s) for s, g in got if base[s - 1])})"
                     if both and v != "off" else "-")
            seeds_shown = [s for s, _ in got] if v != "off" else SEEDS
            sc = [scores.get(v, {}).get(f"{kind}_seed{s}") for s in seeds_shown]
            have = [x for x in sc if x is not None]
            test = f"{statistics.mean(have):.1f}" if have else "-"
            by_seed = ", ".join("-" if x is None else f"{x:.1f}" for x in sc)
            off = [scores["off"].get(f"{kind}_seed{s}") for s in SEEDS]
            off = [x for x in off if x is not None]
            p = "-"
            if mannwhitneyu and v != "off" and len(have) >= 3 and len(off) >= 3:
                p = f"{mannwhitneyu(have, off, alternative='two-sided').pvalue:.2f}"
            shown = f"{m / 1e6:.2f}" if m else "-"
            runs = f"{len(got)}" if v != "off" else f"{len(got)} (steps), 5 (test)"
            lines.append(f"| {label} | {v} | {runs} | {shown} | {ratio} | {test} | {by_seed} | {p} |")
            out_rows.append([label, v, len(got), m if m else "", ratio, test, by_seed, p])
    (root / "summary.md").write_text("\n".join(lines) + "\n")
    with open(root / "summary.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["type", "variant", "runs", "env_steps_per_run", "vs_off", "test_mean", "test_by_seed", "p_vs_off"])
        w.writerows(out_rows)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
