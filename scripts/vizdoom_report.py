#!/usr/bin/python3
"""Tables and figures of the chapter 5 study (thesis 5.5) from `tpg generalize` output.

    /usr/bin/python3 scripts/vizdoom_report.py GEN_DIR [--out DIR]

Reads GEN_DIR/generalization.json, scores.csv and table.csv (written by `tpg generalize RUN_DIR...
--out GEN_DIR`) and each run's log.csv (its `dir`), and writes into DIR (default GEN_DIR):
- table_5_2_<group>.md/.csv: Table 5.2 for each group (`pooled`: every run's agents normalised
  together; `seed<S>`: the TPGd / TPGr pair of seed S), the mean and the best over a type's agents of
  eq. 5.3's sum for each of the 16 task combinations, TPGr - TPGd, the signed rank of the difference;
- wilcoxon.md/.csv: the Wilcoxon signed-rank test of TPGr against TPGd over the 16 combinations, per
  group, on the means and on the bests (scipy.stats.wilcoxon; two-sided, and one-sided each way);
- task_scores.md/.csv: raw per-task scores s_i(g) (mean over the top agents, and the best agent),
  per run;
- seed_level.md/.csv: per task, TPGr against TPGd with the run as the unit: each seed's run means, their
  means over seeds with 95 % t intervals, the seeds each type leads, and the exact sign and Wilcoxon
  tests over the seed pairs (with the smallest p the number of pairs allows);
- fig_5_1 ... fig_5_5: per-task fitness curves (population mean, champion mean and spread, TPGd green,
  TPGr blue, as the thesis), fig_5_6: champion complexity over generations.
Uses numpy, scipy and matplotlib (Debian's python3-numpy, python3-scipy, python3-matplotlib).
"""

import argparse
import csv
import json
import math
import os
import sys

import warnings

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study_report import read_log  # noqa: E402  log.csv as {column: numpy array}, the chapter 6 report's reader

# Before a task's first window its curves are NaN at every run: a mean of NaNs is NaN, not a warning.
warnings.filterwarnings("ignore", message="Mean of empty slice")

# Thesis task names and order (Table 5.2: b, hg, dtl, dtc, tc).
SHORT = {"VizdoomBasic-v0": "b", "VizdoomHealthGathering-v0": "hg", "VizdoomDefendLine-v0": "dtl",
         "VizdoomDefendCenter-v0": "dtc", "VizdoomTakeCover-v0": "tc"}
THESIS_ORDER = ["b", "hg", "dtl", "dtc", "tc"]
TITLE = {"b": "Basic", "hg": "Health Gathering", "dtl": "Defend the Line", "dtc": "Defend the Center",
         "tc": "Take Cover"}
FIGURE = {"b": "5_1", "dtc": "5_2", "dtl": "5_3", "hg": "5_4", "tc": "5_5"}
LABEL = {"tpgd": "TPGd", "tpgr": "TPGr"}
COLOR = {"tpgd": "tab:green", "tpgr": "tab:blue"}
# Thesis Table 5.2 (quoted, never computed): TPGr, TPGd per combination, in its order. Its seventh row
# is printed "b-dtl-dtc" a second time; by the lexicographic order of the others it is hg-dtl-dtc.
THESIS_5_2 = [(152.3, 104.3), (179.6, 75.4), (176.3, 92.6), (166.9, 122.7), (163.6, 139.9), (190.9, 111.0),
              (131.8, 80.3), (128.6, 97.6), (155.8, 68.6), (143.1, 115.9), (210.2, 127.6), (206.9, 144.8),
              (234.2, 115.9), (221.5, 163.2), (186.4, 120.8), (264.8, 168.1)]


def note(msg):
    print("vizdoom_report: " + msg, file=sys.stderr)


def read_csv(path):
    if not os.path.exists(path):
        raise SystemExit(f"{path}: not found (run `tpg generalize RUN_DIR... --out {os.path.dirname(path)}` first)")
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def load(gen_dir):
    path = os.path.join(gen_dir, "generalization.json")
    if not os.path.exists(path):
        raise SystemExit(f"{path}: not found (run `tpg generalize RUN_DIR... --out {gen_dir}` first)")
    with open(path) as f:
        doc = json.load(f)
    if doc.get("format") != "tpg-generalization":
        raise SystemExit(f"{path}: format is {doc.get('format')!r}, expected 'tpg-generalization'")
    runs = doc["runs"]
    if not runs:
        raise SystemExit(f"{path}: no runs")
    tasks = [t["id"] for t in runs[0]["tasks"]]
    unknown = [t for t in tasks if t not in SHORT]
    short = [SHORT.get(t, f"t{i}") for i, t in enumerate(tasks)]
    if unknown:
        note(f"tasks {unknown} are not ViZDoom's five: named t<id>, and thesis figures and order are skipped")
    for r in runs:
        log = os.path.join(r["dir"], "log.csv")
        r["log"] = read_log(log) if os.path.exists(log) else None
        if r["log"] is None:
            note(f"{log} not found: run {r['name']} is left out of the figures")
    return doc, tasks, short


def thesis_order(short):
    """Task ids in the thesis's order (b, hg, dtl, dtc, tc); other tasks after them."""
    return sorted(range(len(short)), key=lambda i: THESIS_ORDER.index(short[i]) if short[i] in THESIS_ORDER else 99)


def agent_table(scores, tasks):
    """Every agent of scores.csv as (keys, m, total): keys (run, rank) sorted, m[i][g] = s_i(g), and
    total[i] = the sum over all tasks of its eq. 5.2-normalised scores, every agent normalised together."""
    agents = {}
    for s in scores:
        agents.setdefault((s["run"], int(s["rank"])), [math.nan] * tasks)[int(s["task"])] = float(s["mean"])
    keys = sorted(agents)
    m = np.array([agents[k] for k in keys])
    lo, hi = m.min(axis=0), m.max(axis=0)
    norm = np.where(hi > lo, 100 * (m - lo) / np.where(hi > lo, hi - lo, 1), 0.0)
    return keys, m, norm.sum(axis=1)


def combination_key(ids, short):
    """Label (thesis names in thesis order) and sort key (Table 5.2's order) of a combination of task ids."""
    names = sorted((short[int(i)] for i in ids), key=lambda s: THESIS_ORDER.index(s) if s in THESIS_ORDER else 99)
    order = tuple(THESIS_ORDER.index(s) if s in THESIS_ORDER else 99 for s in names)
    return "-".join(names), (len(names), order)


def signed_ranks(d):
    """Ranks of |d| (average ranks for ties, zeros excluded as scipy's default 'wilcox'), signed by d."""
    from scipy.stats import rankdata
    d = np.asarray(d, dtype=float)
    nz = d != 0
    r = np.zeros_like(d)
    r[nz] = rankdata(np.abs(d[nz]))
    return np.sign(d) * r


def wilcoxon(a, b):
    """W+, W-, n (non-zero differences), p two-sided, p (a > b), p (a < b)."""
    from scipy.stats import wilcoxon as w
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    sr = signed_ranks(d)
    wp, wm, n = float(sr[sr > 0].sum()), float(-sr[sr < 0].sum()) + 0.0, int((d != 0).sum())
    if n == 0:
        return wp, wm, n, math.nan, math.nan, math.nan
    return (wp, wm, n, float(w(a, b).pvalue), float(w(a, b, alternative="greater").pvalue),
            float(w(a, b, alternative="less").pvalue))


def fmt(v, digits=1):
    if isinstance(v, str):
        return v
    if isinstance(v, (int, np.integer)):
        return str(v)
    if v is None or math.isnan(v):
        return "-"
    if digits == 3:
        return f"{v:.3g}" if v < 0.001 else f"{v:.3f}"
    s = f"{v:.{digits}f}"
    return "0.0" if float(s) == 0 else s


def write_table(out, stem, header, rows, title, notes=(), digits=None):
    digits = digits or {}
    with open(os.path.join(out, stem + ".csv"), "w", newline="") as f:
        wr = csv.writer(f)
        wr.writerow(header)
        for r in rows:
            wr.writerow([repr(float(v)) if isinstance(v, float) else v for v in r])
    lines = [f"# {title}", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        lines.append("| " + " | ".join(fmt(v, digits.get(i, 1)) for i, v in enumerate(r)) + " |")
    lines += [""] + list(notes)
    with open(os.path.join(out, stem + ".md"), "w") as f:
        f.write("\n".join(lines) + "\n")


def table_5_2(table_rows, short, out):
    """Per group: Table 5.2 and the Wilcoxon tests. Returns the Wilcoxon rows."""
    groups = []
    for r in table_rows:
        if r["group"] not in groups:
            groups.append(r["group"])
    wil = []
    for g in groups:
        rows = [r for r in table_rows if r["group"] == g]
        types = sorted({r["type"] for r in rows})
        if not {"tpgd", "tpgr"} <= set(types):
            note(f"group {g}: types {types}; Table 5.2 needs both tpgd and tpgr, skipped")
            continue
        combos = {}
        for r in rows:
            combos.setdefault(r["tasks"], {})[r["type"]] = r
        keyed = sorted(combos.items(), key=lambda kv: combination_key(kv[0].split("-"), short)[1])
        labels = [combination_key(k.split("-"), short)[0] for k, _ in keyed]
        res = {}
        for stat in ("mean", "best"):
            res[stat] = (np.array([float(v["tpgr"][stat]) for _, v in keyed]),
                         np.array([float(v["tpgd"][stat]) for _, v in keyed]))
        ranks = {s: signed_ranks(res[s][0] - res[s][1]) for s in res}
        agents = (int(keyed[0][1]["tpgr"]["agents"]), int(keyed[0][1]["tpgd"]["agents"]))
        # The thesis's values, quoted, where the combinations are its 16 (its five tasks).
        thesis = THESIS_5_2 if sorted(short) == sorted(THESIS_ORDER) and len(labels) == len(THESIS_5_2) else None
        body = []
        for i, lab in enumerate(labels):
            r_m, d_m = res["mean"][0][i], res["mean"][1][i]
            r_b, d_b = res["best"][0][i], res["best"][1][i]
            body.append([lab if len(lab.split("-")) < len(short) else f"all {len(short)} tasks", r_m, d_m, r_m - d_m,
                         float(ranks["mean"][i]), r_b, d_b, r_b - d_b, float(ranks["best"][i])] +
                        (list(thesis[i]) if thesis else [math.nan, math.nan]))
        notes = [f"Agents normalised together (eq. 5.2): {agents[0]} TPGr and {agents[1]} TPGd "
                 f"({'every run' if g == 'pooled' else 'the runs of ' + g}). Each cell is eq. 5.3's sum of "
                 "normalised scores (0..100 per task) over the combination: the mean over a type's agents, "
                 "and its best agent. Rank: the signed rank of |TPGr - TPGd| among the 16 (Wilcoxon's).",
                 "thesis TPGr / TPGd: the thesis's Table 5.2 (one run per type, quoted), rows in its order."]
        write_table(out, f"table_5_2_{g}",
                    ["tasks", "TPGr mean", "TPGd mean", "TPGr - TPGd", "rank", "TPGr best", "TPGd best",
                     "best diff", "best rank", "thesis TPGr", "thesis TPGd"], body, f"Table 5.2 ({g}): generalization over combinations of tasks",
                    notes)
        for s in ("mean", "best"):
            wp, wm, n, p2, pg, pl = wilcoxon(res[s][0], res[s][1])
            wins = int((res[s][0] > res[s][1]).sum())
            wil.append([g, s, agents[0], agents[1], wins, len(labels) - wins, wp, wm, n, p2, pg, pl])
    write_table(out, "wilcoxon",
                ["group", "statistic", "TPGr agents", "TPGd agents", "TPGr wins", "TPGd wins", "W+", "W-", "n",
                 "p two-sided", "p (TPGr > TPGd)", "p (TPGr < TPGd)"], wil,
                "Wilcoxon signed-rank tests of TPGr against TPGd over the task combinations (Table 5.2)",
                ["scipy.stats.wilcoxon (exact distribution for n <= 50 without ties), on the 16 paired "
                 "combination scores of each group; W+ sums the ranks where TPGr is higher. The thesis "
                 "reports TPGr higher on all 16 (W- = 0, significant at 0.05)."],
                digits={9: 3, 10: 3, 11: 3})
    return wil


def task_scores(scores, doc, short, out):
    body = []
    order = thesis_order(short)
    per_type = {}
    for r in doc["runs"]:
        rows = [s for s in scores if s["run"] == r["name"]]
        cells = [r["name"], LABEL.get(r["type"], r["type"]), int(r["seed"])]
        for g in order:
            m = np.array([float(s["mean"]) for s in rows if int(s["task"]) == g])
            cells += [float(m.mean()), float(m.max())]
            per_type.setdefault(r["type"], {}).setdefault(g, []).append(m)
        body.append(cells)
    for t, per in per_type.items():
        cells = [f"all {LABEL.get(t, t)}", LABEL.get(t, t), "-"]
        for g in order:
            m = np.concatenate(per[g])
            cells += [float(m.mean()), float(m.max())]
        body.append(cells)
    header = ["run", "type", "seed"]
    for g in order:
        header += [f"{short[g]} mean", f"{short[g]} best"]
    write_table(out, "task_scores", header, body,
                "Raw task scores s_i(g) of the top agents (mean return over the held-out initialisations)",
                ["'mean': over a run's top agents; 'best': its best agent on that task alone (a different agent "
                 "per task, as the normalisation of eq. 5.2 sees them)."])


def sign_test(wins, n):
    """Exact two-sided sign test: P(|X - n/2| >= |wins - n/2|), X ~ Binomial(n, 1/2)."""
    if n == 0:
        return math.nan
    k = max(wins, n - wins)
    tail = sum(math.comb(n, j) for j in range(k, n + 1)) / 2 ** n
    return min(1.0, 2 * tail)


def seed_level_rows(scores, doc, order):
    """Per task: each seed's TPGd and TPGr run means (mean s_i(g) over the run's top agents), their
    means over seeds with 95 % t intervals, the seeds where TPGr is ahead, and the exact tests over the
    seed pairs (the sign test and scipy's exact Wilcoxon). A run is the unit: its agents share a
    population, so pooling them is pseudo-replication."""
    from scipy.stats import t as student_t
    from scipy.stats import wilcoxon as w
    runs = {(r["type"], int(r["seed"])): r["name"] for r in doc["runs"] if r["type"] in ("tpgd", "tpgr")}
    seeds = sorted(s for (t, s) in runs if t == "tpgd" and ("tpgr", s) in runs)
    rows = []
    for g in order:
        per = {}
        for t in ("tpgd", "tpgr"):
            per[t] = np.array([np.mean([float(x["mean"]) for x in scores
                                        if x["run"] == runs[(t, s)] and int(x["task"]) == g]) for s in seeds])
        n = len(seeds)
        cells = [g]
        for t in ("tpgd", "tpgr"):
            m = float(per[t].mean()) if n else math.nan
            half = float(student_t.ppf(0.975, n - 1) * per[t].std(ddof=1) / math.sqrt(n)) if n > 1 else math.nan
            cells += [m, half]
        d = per["tpgr"] - per["tpgd"]
        wins, losses = int((d > 0).sum()), int((d < 0).sum())
        p_sign = sign_test(wins, wins + losses)
        p_wil = float(w(per["tpgr"], per["tpgd"]).pvalue) if wins + losses > 0 else math.nan
        floor = 2 / 2 ** n if n else math.nan
        verdict = ("TPGr ahead in every seed" if n and wins == n else
                   "TPGd ahead in every seed" if n and losses == n else "mixed")
        rows.append(cells + [wins, losses, n, p_sign, p_wil, floor, verdict])
    return rows


def seed_level(scores, doc, short, out):
    order = thesis_order(short)
    rows = seed_level_rows(scores, doc, order)
    body = [[TITLE.get(short[r[0]], short[r[0]])] + r[1:] for r in rows]
    header = ["task", "TPGd mean over seeds", "TPGd 95 % CI +-", "TPGr mean over seeds", "TPGr 95 % CI +-",
              "seeds TPGr ahead", "seeds TPGd ahead", "seed pairs", "sign test p (two-sided)",
              "Wilcoxon p (two-sided, exact)", "smallest p the pairs allow", "seed level"]
    write_table(out, "seed_level", header, body,
                "Seed-level comparison: each run's mean task score (over its top agents), TPGr against TPGd",
                ["A run is the unit of replication: the top agents of one run share its population, so tests "
                 "over pooled agents (or over the 16 combination sums, which are linear in the 5 per-task "
                 "means) overstate the evidence. With n seed pairs no two-sided exact test can go below "
                 "2 / 2^n (0.0625 for 5 pairs): 5 pairs cannot reach p < 0.05, so a seed-level win is claimed "
                 "only where every pair agrees, and even then it is not significant at 0.05. Intervals: "
                 "mean +- t(0.975, n - 1) x SD / sqrt(n) over the seeds' run means."],
                digits={8: 3, 9: 3, 10: 3})
    return rows


def selected_agents(scores, doc, short, out, tpg="build/tpg", render_dir="renders", seed=0):
    """Per run, the agent with the best sum of pooled normalised scores over every task (eq. 5.2 over
    all agents in scores.csv, eq. 5.3 over all tasks): the run's generalist, whose renders show it on
    each task. Writes selected.md/.csv; returns the render commands."""
    keys, m, total = agent_table(scores, len(short))
    body, cmds = [], []
    runs = {r["name"]: r for r in doc["runs"]}
    for name in runs:
        idx = [i for i, k in enumerate(keys) if k[0] == name]
        if not idx:
            continue
        i = max(idx, key=lambda j: (total[j], -keys[j][1]))
        r = runs[name]
        body.append([name, LABEL.get(r["type"], r["type"]), keys[i][1], float(total[i])] + [float(x) for x in m[i]])
        agent = os.path.join(r["dir"], "top", f"agent_{keys[i][1]}.json")
        for g, t in enumerate(r["tasks"]):
            cmds.append(f"{tpg} play {t['id']} --policy {agent} --episodes 1 --seed {seed} "
                        f"--render {render_dir}/{name}/{short[g]}")
    write_table(out, "selected", ["run", "type", "rank", "all-task sum (pooled)"] + [f"{x} mean" for x in short], body,
                "Each run's generalist: the top agent with the best pooled normalised sum over every task",
                ["Its renders (Freedoom art, not committed: docs/vizdoom.md): scripts/vizdoom_study_renders.sh."])
    return cmds


def training_table(doc, short, out, tau_cycle=25):
    """Per run and task, over the last curriculum cycle of training (its last `tau_cycle` generations:
    each task's last window): the best game score of any root, the population's mean and the
    champion's mean in that window's last generation. The generalist tables above judge held-out play;
    this is what training itself saw."""
    order = thesis_order(short)
    body = []
    for r in doc["runs"]:
        log = r["log"]
        if log is None:
            continue
        n = len(log["generation"])
        cells = [r["name"], LABEL.get(r["type"], r["type"]), n]
        for g in order:
            ks = [k for k in range(max(0, n - tau_cycle), n) if int(log["task"][k]) == g]
            if not ks:
                cells += [math.nan] * 3
                continue
            cells += [float(max(log["task_best"][k] for k in ks)), float(log["task_mean"][ks[-1]]),
                      float(log["champ_mean"][ks[-1]])]
        body.append(cells)
    header = ["run", "type", "generations"]
    for g in order:
        header += [f"{short[g]} best", f"{short[g]} pop", f"{short[g]} champ"]
    write_table(out, "training", header, body,
                "Training: each task's last window (the last curriculum cycle), game scores on the training seeds",
                ["best: the best root's mean over its e episodes in any generation of that window; pop: the "
                 "population's mean and champ: the champion's mean, in the window's last generation."])


def held(log, task_id, col):
    """The column at the generations that played `task_id`, carried forward until the task's next window
    (the thesis plots the population's previously recorded performance); NaN before its first window."""
    y = np.full(len(log["generation"]), np.nan)
    last = np.nan
    for k in range(len(y)):
        if int(log["task"][k]) == task_id:
            last = log[col][k]
        y[k] = last
    return y


def task_figures(doc, short, out, plt, bands="sd"):
    """Figures 5.1-5.5. bands: "sd", the champion's mean +- its SD over its episodes (log.csv's champ_sd;
    the default); "minmax", the max-to-min of the champion's mean over the runs of a type. The thesis's
    shading is the champion's own max-to-min over its evaluations, which log.csv does not keep (only
    their mean and SD), so neither is exactly it: "sd" is the same spread measured otherwise, "minmax"
    the thesis's kind of band over what we have several of, independent runs."""
    for g, s in enumerate(short):
        if s not in FIGURE:
            continue
        fig, ax = plt.subplots(figsize=(7, 4))
        drawn = 0
        for t in ("tpgd", "tpgr"):
            rs = [r for r in doc["runs"] if r["type"] == t and r["log"] is not None]
            if not rs:
                continue
            n = min(len(r["log"]["generation"]) for r in rs)
            pop = np.nanmean([held(r["log"], g, "task_mean")[:n] for r in rs], axis=0)
            cm = np.array([held(r["log"], g, "champ_mean")[:n] for r in rs])
            csd = np.array([held(r["log"], g, "champ_sd")[:n] for r in rs])
            x = np.arange(n)
            ax.plot(x, pop, color=COLOR[t], label=f"{LABEL[t]} population mean ({len(rs)} runs)")
            ax.plot(x, np.nanmean(cm, axis=0), color=COLOR[t], ls="--", label=f"{LABEL[t]} champion mean")
            if bands == "minmax":
                with np.errstate(all="ignore"):
                    lo, hi = np.nanmin(cm, axis=0), np.nanmax(cm, axis=0)
                ax.fill_between(x, lo, hi, color=COLOR[t], alpha=0.2)
            else:
                ax.fill_between(x, np.nanmean(cm - csd, axis=0), np.nanmean(cm + csd, axis=0), color=COLOR[t],
                                alpha=0.2)
            drawn += 1
        if not drawn:
            plt.close(fig)
            note(f"Figure {FIGURE[s]} skipped: no log.csv")
            continue
        ax.set_xlabel("generation")
        ax.set_ylabel("task score (return)")
        band = "max-to-min of the champion mean over runs" if bands == "minmax" else "champion mean +- SD"
        ax.set_title(f"Figure {FIGURE[s].replace('_', '.')}: {TITLE[s]}\n(mean over runs of the last recorded "
                     f"window; band: {band})", fontsize=10)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"fig_{FIGURE[s]}_{s}.png"), dpi=120)
        plt.close(fig)


def complexity_figure(doc, out, plt):
    panels = [("instructions per learner", "champ_inst_reach_all", "champ_learners"),
              ("instructions per team", "champ_inst_reach_all", "champ_teams"),
              ("learners per team", "champ_learners", "champ_teams")]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    for ax, (title, num, den) in zip(axes, panels):
        for t in ("tpgd", "tpgr"):
            rs = [r for r in doc["runs"] if r["type"] == t and r["log"] is not None]
            if not rs:
                continue
            n = min(len(r["log"]["generation"]) for r in rs)
            ys = np.array([r["log"][num][:n] / np.maximum(r["log"][den][:n], 1) for r in rs])
            x = np.arange(n)
            ax.plot(x, ys.mean(axis=0), color=COLOR[t], label=f"{LABEL[t]} ({len(rs)} runs)")
            ax.fill_between(x, ys.min(axis=0), ys.max(axis=0), color=COLOR[t], alpha=0.15)
        ax.set_title(title)
        ax.set_xlabel("generation")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Figure 5.6: complexity of the champion (reachable graph) over generations; band: min-max over runs",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_5_6_complexity.png"), dpi=120)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("gen_dir", help="output folder of `tpg generalize`")
    ap.add_argument("--out", help="where tables and figures go (default: gen_dir)")
    ap.add_argument("--bands", choices=("sd", "minmax"), default="sd",
                    help="Figures 5.1-5.5's shading: the champion's mean +- SD (default) or the max-to-min of the "
                         "champion's mean over the runs of a type (Figure 5.6 always shows min-max over runs)")
    args = ap.parse_args(argv)
    out = args.out or args.gen_dir
    os.makedirs(out, exist_ok=True)
    doc, tasks, short = load(args.gen_dir)
    scores = read_csv(os.path.join(args.gen_dir, "scores.csv"))
    table = read_csv(os.path.join(args.gen_dir, "table.csv"))
    wil = table_5_2(table, short, out)
    task_scores(scores, doc, short, out)
    seed_level(scores, doc, short, out)
    cmds = selected_agents(scores, doc, short, out, render_dir=os.path.join(out, "renders"))
    with open(os.path.join(out, "render_commands.sh"), "w") as f:
        f.write("#!/bin/sh\n# Written by scripts/vizdoom_report.py: each run's generalist (selected.md) on each task.\n")
        f.write("set -e\n" + "\n".join(cmds) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    training_table(doc, short, out)
    task_figures(doc, short, out, plt, args.bands)
    complexity_figure(doc, out, plt)
    for w in wil:
        print(f"{w[0]:>8} {w[1]}: TPGr wins {w[4]} of {w[4] + w[5]}, W+ {w[6]:.1f} W- {w[7]:.1f}, "
              f"p two-sided {w[9]:.4g}")
    print(f"vizdoom_report: wrote tables and figures into {out}")


if __name__ == "__main__":
    main()
