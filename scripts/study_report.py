#!/usr/bin/python3
"""Tables and figures of the BipedalWalker study (thesis 6.4) from `tpg analyze` output.

    /usr/bin/python3 scripts/study_report.py ANALYSIS_DIR [--out DIR]

Reads ANALYSIS_DIR/runs.json (written by `tpg analyze RUN_DIR... --out ANALYSIS_DIR`) and each run's
log.csv (its `run_dir`), and writes into DIR (default ANALYSIS_DIR): table_6_2/6_3/6_4 as .md and .csv,
fig_6_1 ... fig_6_12 as PNG. A figure whose data is absent (no TPGr+SBBr run, a schema-1 log without
the SBBr columns) is skipped with a printed note. Figure 6.13 (renders): scripts/study_renders.sh.
Uses numpy and matplotlib only; docs/analysis.md explains every table and figure.
"""

import argparse
import csv
import json
import math
import os
import sys

import numpy as np

TYPES = ["gp", "sbbr", "tpgr", "tpgr-sbbr"]
LABEL = {"gp": "GP", "sbbr": "SBBr", "tpgr": "TPGr", "tpgr-sbbr": "TPGr+SBBr"}
COLOR = {"gp": "tab:green", "sbbr": "tab:orange", "tpgr": "tab:purple", "tpgr-sbbr": "tab:blue"}

# Published figures, quoted for comparison (never computed here).
# Stable-Baselines3 RL zoo, BipedalWalker-v3 mean returns (rl-baselines3-zoo benchmark table).
SB3_ZOO = [("TQC", 329.8), ("TD3", 306.0), ("A2C", 299.8), ("SAC", 297.7), ("PPO", 287.9), ("DDPG", 197.5),
           ("TRPO", 182.3)]
# Thesis Table 6.2: (mean, median, SD) over 100 episodes of each run's selected champion, runs 1-5.
THESIS_6_2 = {
    "gp": [(236.0, 254.2, 67.5), (155.5, 189.4, 91.7), (186.8, 190.8, 27.4), (294.3, 297.9, 19.8),
           (171.7, 171.9, 21.0)],
    "sbbr": [(267.9, 281.9, 54.7), (31.8, -23.9, 136.9), (189.3, 219.2, 83.1), (121.4, 166.2, 93.8),
             (238.4, 306.7, 118.1)],
    "tpgr": [(142.8, 149.4, 38.5), (120.7, 157.4, 82.4), (173.4, 170.5, 22.3), (218.0, 230.3, 59.7),
             (52.1, 65.7, 42.5)],
    "tpgr-sbbr": [(247.0, 275.5, 77.1), (277.2, 319.0, 103.0), (277.6, 281.7, 22.4), (287.4, 295.0, 32.7),
                  (252.6, 283.1, 88.0)],
}
# Thesis Table 6.2's per-type "Mean" rows as printed (mean over the 5 runs of each column).
THESIS_6_2_MEAN = {"gp": (208.9, 220.84, 45.48), "sbbr": (169.8, 190.0, 97.3), "tpgr": (141.4, 154.7, 49.1),
                   "tpgr-sbbr": (268.4, 290.9, 64.6)}
# Thesis Table 6.4, runs 1-5: learners total / used, instructions total / used (GP: one program).
THESIS_6_4 = {
    "gp": {"inst_total": [28, 34, 16, 72, 13]},
    "sbbr": {"learners_total": [2, 2, 9, 6, 5], "learners_used": [1, 1, 1, 1, 1],
             "inst_total": [170, 110, 669, 338, 486], "inst_used": [157, 104, 420, 277, 222]},
    "tpgr": {"learners_total": [71, 19, 110, 19, 22], "learners_used": [5, 4, 6, 1, 2],
             "inst_total": [4086, 1115, 3902, 1131, 995], "inst_used": [2067, 503, 1134, 847, 332]},
    "tpgr-sbbr": {"learners_total": [12, 12, 19, 8, 9], "learners_used": [2, 1, 2, 1, 1],
                  "inst_total": [616, 605, 599, 456, 460], "inst_used": [375, 517, 476, 423, 275]},
}
BIPEDAL_ACTIONS = ["hip 1", "knee 1", "hip 2", "knee 2"]


def note(msg):
    print("study_report: " + msg, file=sys.stderr)


def read_log(path):
    """log.csv as {column: numpy array} (text columns such as `population` stay lists of strings)."""
    with open(path, newline="") as f:
        first = f.readline()
        if not first.startswith("# tpg log.csv schema "):
            raise SystemExit(f"{path}: line 1: expected '# tpg log.csv schema N', got {first.strip()!r}")
        rows = list(csv.reader(f))
    if not rows:
        raise SystemExit(f"{path}: no header line")
    header, body = rows[0], [r for r in rows[1:] if r]
    cols = {}
    for i, name in enumerate(header):
        cells = [r[i] for r in body]
        try:
            cols[name] = np.array([float(c) for c in cells], dtype=float)  # 'inf', 'nan' too
        except ValueError:
            cols[name] = cells
    cols["_schema"] = int(first.split()[-1])
    return cols


def json_number(v):
    return float(v) if isinstance(v, str) else v


def load(analysis_dir):
    path = os.path.join(analysis_dir, "runs.json")
    if not os.path.exists(path):
        raise SystemExit(f"{path}: not found (run `tpg analyze RUN_DIR... --out {analysis_dir}` first)")
    with open(path) as f:
        doc = json.load(f)
    if doc.get("format") != "tpg-analysis":
        raise SystemExit(f"{path}: format is {doc.get('format')!r}, expected 'tpg-analysis'")
    runs = doc["runs"]
    index = {t: 0 for t in TYPES}
    for r in runs:
        if r["run_type"] not in LABEL:
            raise SystemExit(f"{path}: run {r['name']}: unknown run_type {r['run_type']!r}")
        index[r["run_type"]] += 1
        r["label"] = f"{LABEL[r['run_type']]} {index[r['run_type']]}"
        log = os.path.join(r["run_dir"], "log.csv")
        if os.path.exists(log):
            r["log"] = read_log(log)
        else:
            note(f"{log} not found: run {r['name']} is left out of the fitness figures")
            r["log"] = None
    runs.sort(key=lambda r: (TYPES.index(r["run_type"]), int(r["label"].split()[-1])))
    return runs


def by_type(runs):
    return [(t, [r for r in runs if r["run_type"] == t]) for t in TYPES if any(r["run_type"] == t for r in runs)]


def write_table(out, stem, header, rows, title, notes=()):
    """rows: lists of cells (numbers or strings); written as CSV and a Markdown table."""
    def cell(v, md):
        if isinstance(v, float):
            if math.isnan(v):
                return "" if not md else "-"
            # A value that rounds to zero prints as 0.0, never -0.0.
            return (f"{v:.1f}" if round(v, 1) != 0 else "0.0") if md else repr(v)
        return str(v)

    with open(os.path.join(out, stem + ".csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow([cell(v, False) for v in r])
    lines = [f"# {title}", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        lines.append("| " + " | ".join(cell(v, True) for v in r) + " |")
    lines += [""] + list(notes)
    with open(os.path.join(out, stem + ".md"), "w") as f:
        f.write("\n".join(lines) + "\n")


def stats(r, which):
    s = r["selected"][which]
    return json_number(s["mean"]), json_number(s["median"]), json_number(s["sd"])


def table_6_2(runs, out):
    """Thesis Table 6.2: mean, median, SD of each run's selected champion; per type the mean of each column."""
    header = ["run", "name", "best_of_type", "selected_rank", "select_mean", "select_median", "select_sd",
              "test_mean", "test_median", "test_sd"]
    rows = []
    for t, rs in by_type(runs):
        best = max(rs, key=lambda r: stats(r, "select")[0])
        for r in rs:
            rows.append([r["label"], r["name"], "yes" if r is best else "", r["selected"]["rank"],
                         *stats(r, "select"), *stats(r, "test")])
        cols = np.array([[*stats(r, "select"), *stats(r, "test")] for r in rs])
        rows.append([f"{LABEL[t]} Mean", "", "", "", *cols.mean(axis=0).tolist()])
    ep = runs[0]["protocol"]["episodes"]
    p = runs[0]["protocol"]
    write_table(out, "table_6_2", header, rows, "Table 6.2: selected champions (mean, median, SD of the returns)",
                [f"select: the {ep} selection seeds {p['select_seed']}..{p['select_seed'] + ep - 1} on which the "
                 f"champion was chosen among its run's top {p['top']} agents (thesis 6.4.2; optimistic, as in the "
                 "thesis).",
                 f"test: the same champion on the disjoint seeds {p['test_seed']}..{p['test_seed'] + ep - 1}.",
                 "SD is the population SD. `<Type> Mean` rows average each column over the runs of the type, as "
                 "the thesis's Table 6.2 does. best_of_type: the run whose champion has the best selection mean "
                 "(underlined in the thesis)."])
    return rows


def best_and_mean(rs, which):
    """(best run by selection mean, its `which` mean, mean over runs of the `which` means)."""
    best = max(rs, key=lambda r: stats(r, "select")[0])
    return best, stats(best, which)[0], float(np.mean([stats(r, which)[0] for r in rs]))


def table_6_3(runs, out):
    """Thesis Table 6.3: our best and mean champions next to published results, as ours/theirs ratios."""
    ours = []
    lines = []
    for t, rs in by_type(runs):
        best, best_sel, mean_sel = best_and_mean(rs, "select")
        _, best_test, mean_test = best_and_mean(rs, "test")
        ours.append((f"{LABEL[t]} best", best_test))
        ours.append((f"{LABEL[t]} mean", mean_test))
        th = [m for m, _, _ in THESIS_6_2[t]]
        lines.append([LABEL[t], best["label"], best_sel, best_test, mean_sel, mean_test, max(th),
                      THESIS_6_2_MEAN[t][0]])
    header_a = ["run type", "best run", "best select mean", "best test mean", "mean select", "mean test",
                "thesis best", "thesis mean"]
    refs = [("Stable-Baselines3 zoo", a, s) for a, s in SB3_ZOO]
    refs += [("thesis Table 6.2", f"{LABEL[t]} best", max(m for m, _, _ in THESIS_6_2[t])) for t in TYPES]
    refs += [("thesis Table 6.2", f"{LABEL[t]} mean", THESIS_6_2_MEAN[t][0]) for t in TYPES]
    header_b = ["source", "algorithm", "score"] + [f"{name} / score" for name, _ in ours]
    rows_b = [[src, alg, score] + [v / score for _, v in ours] for src, alg, score in refs]
    # One CSV: our figures first (source "ours"), then every reference with the ratios.
    rows_csv = [["ours (test seeds)", name, v] + [float("nan")] * len(ours) for name, v in ours] + rows_b
    write_table(out, "table_6_3", header_b, rows_csv, "Table 6.3: comparison with published BipedalWalker-v3 results")
    md = ["# Table 6.3: comparison with published BipedalWalker-v3 results", "",
          "Our selected champions per run type (best = the run whose champion has the best selection mean):", "",
          "| " + " | ".join(header_a) + " |", "|" + "---|" * len(header_a)]
    md += ["| " + " | ".join(f"{v:.1f}" if isinstance(v, float) else str(v) for v in r) + " |" for r in lines]
    md += ["", "Ratios ours / theirs (ours = test-seed means; > 1: ours scores higher), as in the thesis's "
           "Table 6.3:", "", "| " + " | ".join(header_b) + " |", "|" + "---|" * len(header_b)]
    md += ["| " + " | ".join([r[0], r[1], f"{r[2]:.1f}"] + [f"{v:.2f}" for v in r[3:]]) + " |" for r in rows_b]
    md += ["", "Stable-Baselines3 zoo: mean return of the published BipedalWalker-v3 agents (rl-baselines3-zoo "
           "benchmark). The thesis's own Table 6.3 compared with [34] on BipedalWalker-v2 (1,000 episodes); its "
           "best GP (294.3), best TPGr+SBBr (287.4) and mean TPGr+SBBr (268.4) are the thesis rows above."]
    with open(os.path.join(out, "table_6_3.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    return lines, rows_b


def table_6_4(runs, out):
    """Thesis Table 6.4: learners and instructions of each champion, total and used (tpg-semantics.md 2)."""
    header = ["run", "learners_total", "learners_used", "action_programs_used", "inst_total", "inst_used",
              "inst_total_eff", "inst_used_eff", "learners_used_test", "inst_used_test", "thesis_learners_total",
              "thesis_learners_used", "thesis_inst_total", "thesis_inst_used"]
    rows = []
    for t, rs in by_type(runs):
        for i, r in enumerate(rs):
            c, u = r["selected"]["complexity_episode"], r["selected"]["complexity_test"]
            th = THESIS_6_4[t]
            ref = [th[k][i] if k in th and i < len(th[k]) else float("nan") for k in
                   ("learners_total", "learners_used", "inst_total", "inst_used")]
            if t == "gp" and i < 5:
                ref[3] = ref[2]  # GP: its one program always runs (thesis "Inst. Total/Used")
            gp = t == "gp"
            rows.append([r["label"], float("nan") if gp else c["learners"], float("nan") if gp else
                         c["learners_winning"], c["action_programs_run"], c["inst_reach_all"], c["inst_exec_all"],
                         c["inst_reach_eff"], c["inst_exec_eff"], float("nan") if gp else u["learners_winning"],
                         u["inst_exec_all"], *ref])
    ints = lambda v: v if isinstance(v, float) else v
    write_table(out, "table_6_4", header, [[ints(v) for v in r] for r in rows],
                "Table 6.4: learners and instructions of the selected champions",
                ["total = reachable from the root; used = in the traced episode on the first selection seed "
                 "(the thesis: 'the amount actually used in an evaluation episode'): learners that won a bid at "
                 "least once, instructions of every program that ran (a program that ran counts whole, introns and "
                 "losing bids included; tpg-semantics.md section 2). _eff: effective instructions only. _test: used "
                 "in at least one of the test episodes. thesis_*: Table 6.4 of the thesis, run i of the same type."])
    return rows


def line_with_band(ax, x, m, s, color, label, scale=1.0):
    ax.plot(x, m, color=color, label=label)
    ax.fill_between(x, m - scale * s, m + scale * s, color=color, alpha=0.2)


def curve(r):
    """Generation and best training fitness so far (best_ever: the TPG population's, in sbbr rows too;
    -inf before its first generation, drawn as a gap)."""
    log = r["log"]
    y = log["best_ever"]
    return log["generation"], np.where(np.isfinite(y), y, np.nan)


def fig_6_1(runs, out, plt):
    groups = [(t, [r for r in rs if r["log"] is not None]) for t, rs in by_type(runs)]
    groups = [(t, rs) for t, rs in groups if rs]
    if not groups:
        return note("Figure 6.1 skipped: no log.csv found")
    fig, axes = plt.subplots(1, len(groups), figsize=(4.2 * len(groups), 3.6), squeeze=False, sharey=True)
    for ax, (t, rs) in zip(axes[0], groups):
        for r in rs:
            ax.plot(*curve(r), label=r["label"])
        ax.set_title(LABEL[t])
        ax.set_xlabel("generation")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("best training fitness so far")
    fig.suptitle("Figure 6.1: fitness curves of each run")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_6_1_fitness_runs.png"), dpi=120)
    plt.close(fig)


def type_curve(ys):
    """Mean and SD over runs of the best training fitness so far, per generation (rows of ys = runs).
    Only where every run has a TPG best: TPGr+SBBr runs get their first one when their first SBBr
    phase ends, which differs between runs, and a mean over the runs that have one so far would fall
    when a run with a lower best joins, so a "best so far" curve would dip. Before that: NaN (a gap)."""
    ys = np.asarray(ys, dtype=float)
    complete = np.isfinite(ys).all(axis=0)
    m = np.where(complete, np.mean(np.where(complete, ys, 0.0), axis=0), np.nan)
    s = np.where(complete, np.std(np.where(complete, ys, 0.0), axis=0), np.nan)
    return m, s


def fig_6_2(runs, out, plt):
    fig, ax = plt.subplots(figsize=(6.5, 4))
    drawn = 0
    for t, rs in by_type(runs):
        rs = [r for r in rs if r["log"] is not None]
        if not rs:
            continue
        n = min(len(r["log"]["generation"]) for r in rs)
        if any(len(r["log"]["generation"]) != n for r in rs):
            note(f"Figure 6.2: {LABEL[t]} runs differ in length; the first {n} generations are averaged")
        ys = np.array([curve(r)[1][:n] for r in rs])
        m, sd = type_curve(ys)
        line_with_band(ax, np.arange(n), m, sd, COLOR[t], f"{LABEL[t]} ({len(rs)} runs)")
        drawn += 1
    if not drawn:
        plt.close(fig)
        return note("Figure 6.2 skipped: no log.csv found")
    ax.set_xlabel("generation")
    ax.set_ylabel("best training fitness so far")
    ax.set_title("Figure 6.2: mean fitness per run type, band = 1 SD over runs\n"
                 "(from the first generation at which every run of the type has a TPG best)", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_6_2_fitness_types.png"), dpi=120)
    plt.close(fig)


def composition(r):
    c, comp = r["selected"]["complexity_episode"], r["selected"]["composition"]
    gp = r["run_type"] == "gp"
    per = lambda inst, n: inst / n if n else float("nan")
    return {"teams": float("nan") if gp else c["teams"], "learners": float("nan") if gp else c["learners"],
            "bid": c["bid_inst_all"], "action": c["act_inst_all"],
            "bid_per": per(c["bid_inst_all"], comp["bid_programs"]),
            "action_per": per(c["act_inst_all"], comp["action_programs"])}


def fig_6_3(runs, out, plt):
    groups = by_type(runs)
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    panels = [(axes[0], ["teams", "learners"], 0.5, "(a) teams and learners, +-1/2 SD", "count"),
              (axes[1], ["bid", "action"], 0.5, "(b) instructions by program type, +-1/2 SD", "instructions"),
              (axes[2], ["bid_per", "action_per"], 0.25, "(c) instructions per program (Fig. 6.4), +-1/4 SD",
               "instructions per program")]
    x = np.arange(len(groups))
    for ax, keys, k, title, ylabel in panels:
        w = 0.8 / len(keys)
        for j, key in enumerate(keys):
            vals = [[composition(r)[key] for r in rs] for _, rs in groups]
            m = np.array([np.nanmean(v) if np.isfinite(v).any() else np.nan for v in vals])
            s = np.array([np.nanstd(v) if np.isfinite(v).any() else np.nan for v in vals])
            ax.bar(x + (j - (len(keys) - 1) / 2) * w, np.nan_to_num(m), w, yerr=np.nan_to_num(k * s), capsize=3,
                   label=key.replace("_per", "").replace("bid", "bid program").replace("action", "action program")
                   if ax is not axes[0] else key)
        ax.set_xticks(x, [LABEL[t] for t, _ in groups])
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3, axis="y")
    fig.suptitle("Figures 6.3 / 6.4: composition of the selected champions (mean over runs; GP has no teams)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_6_3_composition.png"), dpi=120)
    plt.close(fig)


def sbbr_runs(runs):
    return [r for r in runs if r["run_type"] == "tpgr-sbbr" and r["log"] is not None]


def fig_6_5(runs, out, plt):
    rs = [r for r in sbbr_runs(runs) if "sbb_teams" in r["log"] and "sbb_learners" in r["log"]]
    if not rs:
        return note("Figure 6.5 skipped: no TPGr+SBBr run with log.csv columns sbb_teams / sbb_learners (schema 2)")
    n = min(len(r["log"]["generation"]) for r in rs)
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for key, color in (("sbb_teams", "tab:red"), ("sbb_learners", "tab:blue")):
        ys = np.array([r["log"][key][:n] for r in rs])
        line_with_band(ax, np.arange(n), ys.mean(axis=0), ys.std(axis=0), color, key.replace("sbb_", "SBBr "))
    ax.set_yscale("symlog", linthresh=1)
    ax.set_xlabel("generation")
    ax.set_ylabel("count in the TPG population")
    ax.set_title(f"Figure 6.5: SBBr material in the TPGr population ({len(rs)} runs, mean +- SD)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_6_5_sbbr_material.png"), dpi=120)
    plt.close(fig)


def fig_6_6(runs, out, plt):
    rs = [r for r in sbbr_runs(runs) if "population" in r["log"] and "phase" in r["log"]]
    if not rs:
        return note("Figures 6.6-6.10 skipped: no TPGr+SBBr run with log.csv columns population / phase (schema 2)")
    for r in rs:
        log = r["log"]
        pop = np.array(log["population"])
        gen = log["generation"]
        fig, ax = plt.subplots(figsize=(7, 4))
        tpg = pop == "tpg"
        y = np.where(np.isfinite(log["fit_max"]), log["fit_max"], np.nan)
        ax.plot(gen[tpg], y[tpg], color="tab:blue", lw=1, label="TPGr: best of generation")
        champ = np.where(np.isfinite(log["best_ever"]), log["best_ever"], np.nan)
        ax.plot(gen[tpg], champ[tpg], color="navy", lw=1.5, label="TPGr: best ever")
        sb = pop == "sbbr"
        for i, ph in enumerate(sorted(set(log["phase"][sb].astype(int)))):
            m = sb & (log["phase"] == ph)
            ax.plot(gen[m], y[m], color="tab:orange", lw=1, label="SBBr phases: best of generation" if i == 0 else None)
        ax.set_xlabel("generation (TPGr and SBBr generations count toward G)")
        ax.set_ylabel("fitness (mean training return)")
        ax.set_title(f"Figure 6.6-6.10: SBBr phases and TPGr in {r['label']} ({r['name']})")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"fig_6_6_sbbr_phases_{r['name']}.png"), dpi=120)
        plt.close(fig)


def fig_6_11(runs, out, plt):
    fig, axes = plt.subplots(2, 1, figsize=(max(6, 0.7 * len(runs) + 2), 7.5), sharey=True)
    for ax, which, title in ((axes[0], "select_returns", "selection seeds (where the champion was chosen)"),
                             (axes[1], "test_returns", "disjoint test seeds")):
        data = [np.array([json_number(v) for v in r["selected"][which]]) for r in runs]
        pos = np.arange(1, len(runs) + 1)
        parts = ax.violinplot(data, pos, points=500, showextrema=False)
        for body, r in zip(parts["bodies"], runs):
            body.set_facecolor(COLOR[r["run_type"]])
            body.set_alpha(0.45)
        ax.hlines([d.mean() for d in data], pos - 0.3, pos + 0.3, color="blue", lw=2, label="mean")
        ax.hlines([np.median(d) for d in data], pos - 0.3, pos + 0.3, color="red", lw=2, label="median")
        ax.set_xticks(pos, [r["label"] for r in runs], rotation=45, ha="right", fontsize=8)
        ax.set_ylabel("episode return")
        ax.set_title(f"{len(data[0])} episodes, {title}", fontsize=10)
        ax.grid(alpha=0.3, axis="y")
        ax.legend(fontsize=8, loc="lower right")
    fig.suptitle("Figure 6.11: score distributions of the selected champions")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_6_11_scores.png"), dpi=120)
    plt.close(fig)


def fig_6_12(runs, out, plt):
    for r in runs:
        a = r["selected"]["actions"]
        v = np.array([[json_number(x) for x in row] for row in a["values"]], dtype=float).reshape(-1, a["dims"])
        if v.size == 0:
            note(f"Figure 6.12 skipped for {r['name']}: no recorded actions")
            continue
        names = BIPEDAL_ACTIONS if r["env"].startswith("BipedalWalker") and a["dims"] == 4 else \
            [f"a{j}" for j in range(a["dims"])]
        used = [n for n, u in zip(names, a["dim_used"]) if u]
        leaves = a["leaf_learner"]
        ids = sorted(set(leaves))
        fig, (ax, ax2) = plt.subplots(2, 1, figsize=(10, 2.6 + 0.35 * a["dims"]), sharex=True,
                                      gridspec_kw={"height_ratios": [max(2, a["dims"]), 0.6]})
        lo, hi = float(np.min(a["low"])), float(np.max(a["high"]))
        im = ax.imshow(v.T, aspect="auto", cmap="coolwarm", vmin=lo, vmax=hi, interpolation="nearest")
        ax.set_yticks(range(a["dims"]), names)
        fig.colorbar(im, ax=[ax, ax2], label="action value")
        ax.set_title(f"Figure 6.12: {r['label']} ({r['name']}), seed {a['seed']}, first {a['frames']} frames; "
                     f"dimensions used: {', '.join(used) if used else 'none'}", fontsize=9)
        ax2.imshow(np.array([[ids.index(l) for l in leaves]]), aspect="auto", cmap="tab10",
                   vmin=0, vmax=9, interpolation="nearest")
        ax2.set_yticks([0], ["leaf"])
        if len(ids) <= 10:
            from matplotlib.patches import Patch
            cmap = plt.get_cmap("tab10")
            ax2.legend(handles=[Patch(color=cmap(i), label=f"L{l}") for i, l in enumerate(ids)], ncol=len(ids),
                       fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -1.5), frameon=False)
        ax2.set_xlabel(f"frame ({len(ids)} distinct action learner{'s' if len(ids) != 1 else ''}: "
                       f"{', '.join('L' + str(i) for i in ids[:8])}{' ...' if len(ids) > 8 else ''})")
        fig.savefig(os.path.join(out, f"fig_6_12_actions_{r['name']}.png"), dpi=120, bbox_inches="tight")
        plt.close(fig)


def render_commands(runs, tpg="build/tpg", out="renders"):
    cmds = []
    for r in runs:
        if not r["env"].startswith("BipedalWalker"):
            continue
        seed = r["protocol"]["select_seed"]
        cmds.append(f"{tpg} play {r['env']} --policy {r['selected']['file']} --episodes 1 --seed {seed} "
                    f"--render {os.path.join(out, r['name'])}")
    return cmds


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("analysis_dir", help="output folder of `tpg analyze`")
    ap.add_argument("--out", help="where tables and figures go (default: analysis_dir)")
    args = ap.parse_args(argv)
    out = args.out or args.analysis_dir
    os.makedirs(out, exist_ok=True)
    runs = load(args.analysis_dir)
    if not runs:
        raise SystemExit(f"{args.analysis_dir}/runs.json holds no runs")
    table_6_2(runs, out)
    table_6_3(runs, out)
    table_6_4(runs, out)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    for fig in (fig_6_1, fig_6_2, fig_6_3, fig_6_5, fig_6_6, fig_6_11, fig_6_12):
        fig(runs, out, plt)
    cmds = render_commands(runs, out=os.path.join(out, "renders"))
    if cmds:
        print("Figure 6.13 (renders of the selected champions): scripts/study_renders.sh " + args.analysis_dir +
              "\n  or:\n  " + "\n  ".join(cmds))
    print(f"study_report: wrote tables and figures into {out}")


if __name__ == "__main__":
    main()
