#!/usr/bin/python3
"""scripts/study_report.py on a synthetic analysis folder with known values: Table 6.2/6.3/6.4
numbers recomputed here, figures written, figures without data skipped with a note."""

import contextlib
import csv
import importlib.util
import io
import json
import math
import os
import statistics
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "study_report.py")
spec = importlib.util.spec_from_file_location("study_report", SCRIPT)
report = importlib.util.module_from_spec(spec)
spec.loader.exec_module(report)

LOG1 = "generation,fit_max,best_ever,champ_mean\n"
LOG2 = ("generation,fit_max,best_ever,champ_mean,population,phase,phase_generation,sbb_teams,sbb_learners\n")


def summary(v):
    return {"mean": statistics.fmean(v), "median": statistics.median(v), "sd": statistics.pstdev(v),
            "min": min(v), "max": max(v)}


def complexity(learners, won, total, used):
    return {"teams": 1, "learners": learners, "learners_bidding": learners, "learners_winning": won,
            "action_programs_run": won, "inst_reach_all": total, "inst_reach_eff": total // 2,
            "inst_exec_all": used, "inst_exec_eff": used // 2, "bid_inst_all": total - 10, "act_inst_all": 10}


def make_run(root, name, run_type, select, test, learners, won, total, used, schema2=False):
    d = os.path.join(root, "runs", name)
    os.makedirs(d)
    with open(os.path.join(d, "log.csv"), "w") as f:
        f.write(f"# tpg log.csv schema {2 if schema2 else 1}\n")
        if schema2:
            f.write(LOG2)
            f.write("0,5,-inf,0,sbbr,1,0,0,0\n1,6,-inf,0,sbbr,1,1,0,0\n2,3,3,3,tpg,1,0,2,4\n3,4,4,4,tpg,1,0,3,8\n")
        else:
            f.write(LOG1)
            f.write("0,1,1,1\n1,3,3,3\n2,2,3,3\n3,5,5,5\n")
    return {
        "format": "tpg-run-analysis", "version": 1, "name": name, "run_dir": d, "run_type": run_type,
        "algorithm": "tpg", "env": "BipedalWalker-v3", "seed": 1, "generations": 4, "final_best_ever": 5,
        "top_from_champion": False,
        "protocol": {"episodes": len(select), "select_seed": 0, "test_seed": 100000, "top": 5, "action_frames": 3},
        "candidates": [{"rank": 2, "file": d + "/top/agent_2.json", "training_fitness": 1.0,
                        "summary": summary(select), "returns": select}],
        "selected": {"rank": 2, "file": d + "/top/agent_2.json", "training_fitness": 1.0, "select": summary(select),
                     "test": summary(test), "select_returns": select, "test_returns": test,
                     "composition": {"bid_programs": learners, "action_programs": 1},
                     "complexity_episode": complexity(learners, won, total, used),
                     "complexity_test": complexity(learners, won + 1, total, used + 1),
                     "actions": {"seed": 0, "frames": 3, "dims": 4, "low": [-1] * 4, "high": [1] * 4,
                                 "dim_used": [True, False, True, False], "leaf_learner": [7, 7, 9],
                                 "values": [[0.5, 0, -1, 0], [1, 0, 1, 0], [-0.5, 0, 0, 0]]}},
    }


def read_text(path):
    with open(path) as f:
        return f.read()


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class StudyReport(unittest.TestCase):
    def build(self, with_sbbr):
        self.tmp = tempfile.TemporaryDirectory()
        root = self.tmp.name
        runs = [make_run(root, "gp-a", "gp", [100, 200, 300, 400], [90, 210, 280, 390], 0, 0, 40, 40),
                make_run(root, "gp-b", "gp", [250, 260, 270, 900], [240, 250, 260, 270], 0, 0, 30, 30)]
        if with_sbbr:
            runs.append(make_run(root, "mix", "tpgr-sbbr", [-10, 10, 20, 30], [0, 5, 10, 15], 8, 1, 456, 423,
                                 schema2=True))
        self.out = os.path.join(root, "analysis")
        os.makedirs(self.out)
        with open(os.path.join(self.out, "runs.json"), "w") as f:
            json.dump({"format": "tpg-analysis", "version": 1, "runs": runs}, f)
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            report.main([self.out])
        return err.getvalue()

    def tearDown(self):
        if hasattr(self, "tmp"):
            self.tmp.cleanup()

    def test_table_6_2_per_run_and_type_means(self):
        self.build(with_sbbr=True)
        rows = {r["run"]: r for r in read_csv(os.path.join(self.out, "table_6_2.csv"))}
        self.assertEqual(rows["GP 1"]["name"], "gp-a")
        self.assertEqual(rows["GP 1"]["best_of_type"], "")
        self.assertEqual(rows["GP 2"]["best_of_type"], "yes")
        self.assertAlmostEqual(float(rows["GP 1"]["select_mean"]), 250.0)
        self.assertAlmostEqual(float(rows["GP 1"]["select_median"]), 250.0)
        self.assertAlmostEqual(float(rows["GP 1"]["select_sd"]), statistics.pstdev([100, 200, 300, 400]))
        self.assertAlmostEqual(float(rows["GP 2"]["select_mean"]), 420.0)
        self.assertAlmostEqual(float(rows["GP 2"]["test_mean"]), 255.0)
        # Per type: the mean over runs of each column (thesis Table 6.2's "GP Mean" row).
        self.assertAlmostEqual(float(rows["GP Mean"]["select_mean"]), (250 + 420) / 2)
        self.assertAlmostEqual(float(rows["GP Mean"]["select_median"]), (250 + 265) / 2)
        self.assertAlmostEqual(float(rows["GP Mean"]["test_mean"]), (242.5 + 255) / 2)
        self.assertAlmostEqual(float(rows["TPGr+SBBr 1"]["test_median"]), 7.5)
        self.assertIn("| GP Mean |", read_text(os.path.join(self.out, "table_6_2.md")))

    def test_table_6_3_best_by_selection_mean_and_ratios(self):
        self.build(with_sbbr=True)
        rows = read_csv(os.path.join(self.out, "table_6_3.csv"))
        ours = {r["algorithm"]: float(r["score"]) for r in rows if r["source"].startswith("ours")}
        # GP best = the run with the best selection mean (gp-b, 420), scored on its test seeds (255).
        self.assertAlmostEqual(ours["GP best"], 255.0)
        self.assertAlmostEqual(ours["GP mean"], (242.5 + 255) / 2)
        self.assertAlmostEqual(ours["TPGr+SBBr best"], 7.5)
        tqc = next(r for r in rows if r["algorithm"] == "TQC")
        self.assertAlmostEqual(float(tqc["score"]), 329.8)
        self.assertAlmostEqual(float(tqc["GP best / score"]), 255.0 / 329.8)
        thesis = next(r for r in rows if r["algorithm"] == "TPGr+SBBr mean" and r["source"].startswith("thesis"))
        self.assertAlmostEqual(float(thesis["score"]), 268.4)
        self.assertAlmostEqual(float(thesis["TPGr+SBBr mean / score"]), 7.5 / 268.4)
        md = read_text(os.path.join(self.out, "table_6_3.md"))
        self.assertIn("| GP | GP 2 | 420.0 | 255.0 |", md)

    def test_table_6_4_counts(self):
        self.build(with_sbbr=True)
        rows = {r["run"]: r for r in read_csv(os.path.join(self.out, "table_6_4.csv"))}
        mix = rows["TPGr+SBBr 1"]
        self.assertEqual(mix["learners_total"], "8")
        self.assertEqual(mix["learners_used"], "1")
        self.assertEqual(mix["inst_total"], "456")
        self.assertEqual(mix["inst_used"], "423")
        self.assertEqual(mix["inst_used_test"], "424")
        self.assertEqual(mix["thesis_inst_total"], "616")  # thesis Table 6.4, TPGr+SBBr run 1
        self.assertEqual(rows["GP 1"]["learners_total"], "")  # GP has no learners
        self.assertEqual(rows["GP 1"]["thesis_inst_used"], "28")

    def test_figures_written_and_absent_data_skipped(self):
        self.build(with_sbbr=True)
        for f in ("fig_6_1_fitness_runs.png", "fig_6_2_fitness_types.png", "fig_6_3_composition.png",
                  "fig_6_5_sbbr_material.png", "fig_6_6_sbbr_phases_mix.png", "fig_6_11_scores.png",
                  "fig_6_12_actions_gp-a.png", "fig_6_12_actions_mix.png"):
            self.assertTrue(os.path.getsize(os.path.join(self.out, f)) > 1000, f)
        self.tearDown()
        err = self.build(with_sbbr=False)
        self.assertIn("Figure 6.5 skipped", err)
        self.assertIn("Figures 6.6-6.10 skipped", err)
        self.assertFalse(os.path.exists(os.path.join(self.out, "fig_6_5_sbbr_material.png")))
        self.assertTrue(os.path.exists(os.path.join(self.out, "table_6_2.md")))

    def test_type_curve_never_falls_when_runs_start_at_different_generations(self):
        # Run b gets its first TPG best two generations after run a, and lower: a mean over the runs
        # that have one would fall from 10 to 5.5 there. The curve starts when both have one.
        inf = float("inf")
        ys = [[-inf, 10, 10, 10, 12], [-inf, -inf, -inf, 1, 2]]
        ys = [[v if math.isfinite(v) else float("nan") for v in y] for y in ys]
        m, s = report.type_curve(ys)
        self.assertTrue(all(math.isnan(v) for v in m[:3]))
        self.assertEqual(list(m[3:]), [5.5, 7.0])
        self.assertEqual(list(s[3:]), [4.5, 5.0])
        finite = [v for v in m if math.isfinite(v)]
        self.assertTrue(all(b >= a for a, b in zip(finite, finite[1:])))

    def test_missing_runs_json_is_named(self):
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaises(SystemExit) as e:
                report.main([d])
            self.assertIn("runs.json", str(e.exception))


if __name__ == "__main__":
    unittest.main()
