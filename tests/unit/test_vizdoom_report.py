#!/usr/bin/python3
"""scripts/vizdoom_report.py on a synthetic `tpg generalize` folder: Table 5.2 in the thesis's order,
signed ranks and Wilcoxon p-values recomputed here, per-task raw scores, figures written."""

import csv
import importlib.util
import io
import json
import math
import contextlib
import os
import sys
import tempfile
import unittest

import numpy as np
from scipy.stats import wilcoxon

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "vizdoom_report.py")
spec = importlib.util.spec_from_file_location("vizdoom_report", SCRIPT)
report = importlib.util.module_from_spec(spec)
spec.loader.exec_module(report)

TASKS = ["VizdoomBasic-v0", "VizdoomDefendCenter-v0", "VizdoomDefendLine-v0", "VizdoomHealthGathering-v0",
         "VizdoomTakeCover-v0"]
COMBOS = [c for k in (3, 4, 5) for c in __import__("itertools").combinations(range(5), k)]


def write_log(path, gens):
    with open(path, "w") as f:
        f.write("# tpg log.csv schema 3\n")
        f.write("generation,task,task_best,task_mean,champ_mean,champ_sd,champ_inst_reach_all,champ_learners,"
                "champ_teams\n")
        for g in range(gens):
            f.write(f"{g},{(g // 2) % 5},{g + 1},{g},{2 * g},1,{100 + g},{10},{2}\n")


class Report(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        root = self.tmp.name
        runs = []
        table = ["group,tasks,type,agents,mean,best"]
        self.mean = {}
        rng = np.random.default_rng(3)
        for t in ("tpgd", "tpgr"):
            d = os.path.join(root, f"{t}_seed1")
            os.makedirs(d)
            write_log(os.path.join(d, "log.csv"), 20)
            runs.append({"name": f"{t}_seed1", "dir": d, "type": t, "seed": 1, "generations": 20,
                         "tasks": [{"id": x, "env_params": {}} for x in TASKS], "agents": []})
            vals = rng.uniform(0, 300, size=len(COMBOS))
            self.mean[t] = vals
            for group in ("pooled", "seed1"):
                for c, v in zip(COMBOS, vals):
                    table.append(f"{group},{'-'.join(map(str, c))},{t},20,{v},{v + 10}")
        with open(os.path.join(root, "generalization.json"), "w") as f:
            json.dump({"format": "tpg-generalization", "version": 1, "options": {}, "runs": runs}, f)
        with open(os.path.join(root, "table.csv"), "w") as f:
            f.write("\n".join(table) + "\n")
        with open(os.path.join(root, "scores.csv"), "w") as f:
            f.write("run,type,seed,rank,training_fitness,task,env,episodes,mean,sd,median,min,max\n")
            for t, base in (("tpgd", 1.0), ("tpgr", 2.0)):
                for rank in (1, 2):
                    for g, env in enumerate(TASKS):
                        m = base * (g + 1) * rank
                        f.write(f"{t}_seed1,{t},1,{rank},1,{g},{env},50,{m},0,{m},{m},{m}\n")
        self.root = root

    def tearDown(self):
        self.tmp.cleanup()

    def test_tables_and_figures(self):
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            report.main([self.root])
        with open(os.path.join(self.root, "table_5_2_pooled.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 16)
        # The thesis's order and names: b, hg, dtl, dtc, tc.
        self.assertEqual([r["tasks"] for r in rows[:7]],
                         ["b-hg-dtl", "b-hg-dtc", "b-hg-tc", "b-dtl-dtc", "b-dtl-tc", "b-dtc-tc", "hg-dtl-dtc"])
        self.assertEqual(rows[10]["tasks"], "b-hg-dtl-dtc")
        self.assertEqual(rows[15]["tasks"], "all 5 tasks")
        # b-hg-dtl is our ids {0, 3, 2}: combination (0, 2, 3).
        k = COMBOS.index((0, 2, 3))
        self.assertAlmostEqual(float(rows[0]["TPGr mean"]), self.mean["tpgr"][k])
        self.assertAlmostEqual(float(rows[0]["TPGd best"]), self.mean["tpgd"][k] + 10)
        d = self.mean["tpgr"] - self.mean["tpgd"]
        ranks = np.argsort(np.argsort(np.abs(d))) + 1
        self.assertAlmostEqual(float(rows[0]["rank"]), np.sign(d[k]) * ranks[k])
        with open(os.path.join(self.root, "wilcoxon.csv"), newline="") as f:
            w = list(csv.DictReader(f))
        self.assertEqual([(r["group"], r["statistic"]) for r in w],
                         [("pooled", "mean"), ("pooled", "best"), ("seed1", "mean"), ("seed1", "best")])
        self.assertAlmostEqual(float(w[0]["p two-sided"]), wilcoxon(self.mean["tpgr"], self.mean["tpgd"]).pvalue)
        self.assertAlmostEqual(float(w[0]["W+"]) + float(w[0]["W-"]), 16 * 17 / 2)
        self.assertEqual(int(w[0]["TPGr wins"]), int((d > 0).sum()))
        with open(os.path.join(self.root, "task_scores.csv"), newline="") as f:
            ts = list(csv.DictReader(f))
        # TPGr's hg (task id 3): agents score 2*4*1 and 2*4*2.
        self.assertAlmostEqual(float(ts[1]["hg mean"]), 12.0)
        self.assertAlmostEqual(float(ts[1]["hg best"]), 16.0)
        # Training: Basic (task 0) played at generations 0, 1, 10, 11 of the 20.
        with open(os.path.join(self.root, "training.csv"), newline="") as f:
            tr = list(csv.DictReader(f))
        self.assertEqual(float(tr[0]["b best"]), 12.0)
        self.assertEqual(float(tr[0]["b pop"]), 11.0)
        self.assertEqual(float(tr[0]["b champ"]), 22.0)
        for name in ("fig_5_1_b", "fig_5_2_dtc", "fig_5_3_dtl", "fig_5_4_hg", "fig_5_5_tc", "fig_5_6_complexity"):
            self.assertGreater(os.path.getsize(os.path.join(self.root, name + ".png")), 1000, name)

    def test_minmax_bands_draw_other_figures(self):
        # --bands minmax shades Figures 5.1-5.5 by the champion mean's max-to-min over runs: other pixels
        # than the default's SD band; Figure 5.6 is the same either way.
        other = os.path.join(self.root, "minmax")
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            report.main([self.root])
            report.main([self.root, "--out", other, "--bands", "minmax"])
        def png(d, name):
            with open(os.path.join(d, name + ".png"), "rb") as f:
                return f.read()
        self.assertNotEqual(png(self.root, "fig_5_1_b"), png(other, "fig_5_1_b"))
        self.assertEqual(png(self.root, "fig_5_6_complexity"), png(other, "fig_5_6_complexity"))
        with self.assertRaises(SystemExit):
            with contextlib.redirect_stderr(io.StringIO()):
                report.main([self.root, "--bands", "range"])

    def test_held_curve_carries_the_last_window_forward(self):
        log = {"generation": np.arange(6), "task": np.array([1, 1, 0, 0, 1, 1]),
               "x": np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])}
        y = report.held(log, 0, "x")
        self.assertTrue(np.isnan(y[:2]).all())
        self.assertEqual(list(y[2:]), [3.0, 4.0, 4.0, 4.0])


class SeedLevel(unittest.TestCase):
    """The seed-level comparison (issue 35 item 5) on hand-computed values: three seed pairs, task 0.
    TPGd run means 2, 2, 6 (agents 1 and 3; 2 and 2; 5 and 7), TPGr 5, 3, 4: differences 3, 1, -2."""

    def test_hand_computed(self):
        self.assertAlmostEqual(report.sign_test(5, 5), 0.0625)
        self.assertAlmostEqual(report.sign_test(0, 5), 0.0625)
        self.assertAlmostEqual(report.sign_test(4, 5), 0.375)   # 2 x (5 + 1) / 32
        self.assertAlmostEqual(report.sign_test(2, 3), 1.0)
        agents = {("tpgd", 1): (1, 3), ("tpgd", 2): (2, 2), ("tpgd", 3): (5, 7),
                  ("tpgr", 1): (4, 6), ("tpgr", 2): (3, 3), ("tpgr", 3): (4, 4)}
        doc = {"runs": [{"name": f"{t}_seed{s}", "type": t, "seed": s} for (t, s) in agents]}
        scores = [{"run": f"{t}_seed{s}", "task": "0", "mean": str(v)} for (t, s), vs in agents.items() for v in vs]
        (row,) = report.seed_level_rows(scores, doc, [0])
        task, d_mean, d_half, r_mean, r_half, wins, losses, n, p_sign, p_wil, floor, verdict = row
        self.assertEqual(task, 0)
        self.assertAlmostEqual(d_mean, 10 / 3)
        # SD of (2, 2, 6) = sqrt(16 / 3); t(0.975, 2) = 4.302652729...
        self.assertAlmostEqual(d_half, 4.302652729911275 * math.sqrt(16 / 3) / math.sqrt(3), places=9)
        self.assertAlmostEqual(r_mean, 4.0)
        self.assertAlmostEqual(r_half, 4.302652729911275 * 1.0 / math.sqrt(3), places=9)
        self.assertEqual((wins, losses, n), (2, 1, 3))
        self.assertAlmostEqual(p_sign, 1.0)
        # Exact Wilcoxon on 3 pairs: |d| ranks 3, 1, 2; W- = 2; P(W- <= 2) = 3 / 8 each side: p = 0.75.
        self.assertAlmostEqual(p_wil, 0.75)
        self.assertAlmostEqual(floor, 0.25)
        self.assertEqual(verdict, "mixed")


if __name__ == "__main__":
    unittest.main()
