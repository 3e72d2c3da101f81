#!/usr/bin/python3
"""The result scripts on real `cdas evaluate` output: results_table.py lists a policy that two runs
of the same trials share once and pairs every row with the reference; pick_best.py names the run
with fewer censored measurements and names a bad argument; cost_with_sensing.py gives what a run at
that sensing time gives; recovery_by_cost.py counts a trial only once its recovery's cost is within the
budget; plot_eval.py draws its three figures. Usage: test_result_scripts.py CDAS SCRIPTS_DIR"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

CDAS, SCRIPTS = sys.argv[1], sys.argv[2]
PY = "/usr/bin/python3"


def evaluate(out_dir, policies, *extra):
    subprocess.run([CDAS, "evaluate", "-q", *extra, "--set", "grid.rows=1", "--set", "grid.cols=16", "--set", "eval.trials=6",
                    "--set", "eval.max_measurements=10", "--set", f"eval.policies=[{', '.join(policies)}]",
                    "--set", "eval.reference=eig", "--set", "eval.stop_at_recovery=true", "--set", "eval.plots=false",
                    "--set", "threads=1", "--set", f"eval.out_dir={out_dir}"], check=True, stdout=subprocess.DEVNULL)
    return os.path.join(out_dir, "results.json")


class ResultScripts(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.a = evaluate(os.path.join(cls.tmp.name, "a"), ["eig", "random"])
        cls.b = evaluate(os.path.join(cls.tmp.name, "b"), ["eig", "ts"])

    def script(self, name, *args, check=True):
        return subprocess.run([PY, os.path.join(SCRIPTS, name), *args], capture_output=True, text=True, check=check)

    def test_table_lists_shared_reference_once(self):
        rows = [l for l in self.script("results_table.py", self.a, self.b).stdout.splitlines() if l.startswith("| 1x16")]
        self.assertEqual([r.split("|")[2].strip() for r in rows], ["eig", "random", "ts"])
        self.assertIn("reference", rows[0])
        self.assertIn("6 (0)", rows[1])

    def test_pick_best_names_fewer_censored_measurements(self):
        means = {}
        for label, path in (("a", self.a), ("b", self.b)):
            with open(path) as f:
                p = json.load(f)["policies"]
            means[label] = p["random" if label == "a" else "ts"]["censored_measurements"]["mean"]
        with open(self.a) as f:
            res = json.load(f)
        res["policies"]["ts"] = res["policies"]["random"]  # both runs now have a 'ts' to compare
        fake = os.path.join(self.tmp.name, "a_ts.json")
        with open(fake, "w") as f:
            json.dump(res, f)
        picked = self.script("pick_best.py", "--policy", "ts", f"a={fake}", f"b={self.b}").stdout.strip()
        self.assertEqual(picked, "a" if means["a"] <= means["b"] else "b")
        tie = self.script("pick_best.py", "--policy", "eig", f"first={self.a}", f"second={self.b}").stdout.strip()
        self.assertEqual(tie, "first")  # the same EIG trials: a tie goes to the first

    def test_cost_with_sensing_matches_a_run_at_that_sensing_time(self):
        at50 = evaluate(os.path.join(self.tmp.name, "cs50"), ["eig", "random"], "--set", "cost.sensing_s=50")
        with open(at50) as f:
            p = json.load(f)["policies"]
        out = self.script("cost_with_sensing.py", self.a, "50").stdout.splitlines()
        for policy, line in zip(["eig", "random"], out):
            self.assertTrue(line.startswith(f"{policy}: {p[policy]['censored_cost_s']['mean']:.1f} ± "), line)
        teams = self.script("cost_with_sensing.py", evaluate(os.path.join(self.tmp.name, "team"), ["eig"], "--set",
                                                             "team.agents=2"), "50", check=False)
        self.assertNotEqual(teams.returncode, 0)
        self.assertIn("2 agents; this holds for one agent only", teams.stderr)

    def test_recovery_by_cost_counts_trials_recovered_within_the_budget(self):
        with open(self.a) as f:
            res = json.load(f)
        trials = res["policies"]["random"]["trials"]
        recovered = [t for t in trials if t["first_recovery"] is not None]
        self.assertTrue(recovered)  # the tiny run has something to count

        def rates(budget):
            lines = self.script("recovery_by_cost.py", self.a, str(budget)).stdout.splitlines()
            return {l.split(":")[0]: float(l.split(":")[1].split("±")[0]) for l in lines}

        self.assertEqual(rates(1e9)["random"], round(len(recovered) / len(trials), 2))  # every recovery counts
        self.assertEqual(rates(-1)["random"], 0.0)
        cheapest = min(t["cost_to_recovery_s"] for t in recovered)
        at = sum(t["cost_to_recovery_s"] <= cheapest for t in recovered) / len(trials)
        self.assertEqual(rates(cheapest)["random"], round(at, 2))  # a recovery at exactly B counts
        bad = self.script("recovery_by_cost.py", self.a, "ten", check=False)
        self.assertNotEqual(bad.returncode, 0)
        self.assertIn("BUDGET_S: expected seconds of team cost, got 'ten'", bad.stderr)
        plots = os.path.join(self.tmp.name, "plots")
        os.makedirs(plots)
        self.script("plot_eval.py", self.a, plots)
        for png in ("recovery.png", "cost.png", "recovery_by_cost.png"):
            self.assertGreater(os.path.getsize(os.path.join(plots, png)), 1000, png)

    def test_pick_best_names_what_is_wrong(self):
        bad = self.script("pick_best.py", "no_equals_sign", check=False)
        self.assertNotEqual(bad.returncode, 0)
        self.assertIn("'no_equals_sign' is not LABEL=path/to/results.json", bad.stderr)
        missing = self.script("pick_best.py", "--policy", "das", f"a={self.a}", check=False)
        self.assertNotEqual(missing.returncode, 0)
        self.assertIn("has no policy 'das' (it has eig, random)", missing.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
