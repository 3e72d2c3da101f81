#!/usr/bin/python3
"""cdas view's page in a real browser (Debian's chromium, headless): stepping the timeline changes
the colour of the cell a measurement sensed, the true targets are drawn at their cells, both
policies are shown side by side, and the page logs no console error; and the page refers to
nothing outside itself. Usage: test_viewer.py CDAS"""
import html
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

CDAS = sys.argv[1]
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def page_state(page, fragment):
    """The page's state after it ran, from chromium's DOM dump, and chromium's log."""
    r = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr", "--v=0",
                        "--virtual-time-budget=5000", "--dump-dom", f"file://{page}#{fragment}"],
                       capture_output=True, text=True, timeout=120)
    m = re.search(r'<pre id="state" hidden="">(.*?)</pre>', r.stdout, re.S)
    if not m:
        raise AssertionError(f"no state in the page; chromium said:\n{r.stderr[-3000:]}")
    return json.loads(html.unescape(m.group(1))), r.stderr


def is_red(pixel):
    return pixel[0] > 180 and pixel[1] < 90 and pixel[2] < 90


class Viewer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if CHROMIUM is None:
            raise AssertionError(
                "chromium is not installed (scripts/install-deps.sh installs Debian's chromium)")
        cls.tmp = tempfile.TemporaryDirectory()
        t = cls.tmp.name
        subprocess.run([CDAS, "evaluate", "-q", "--set", "grid.rows=8", "--set", "grid.cols=8", "--set", "team.agents=3",
                        "--set", "targets.k=4", "--set", "eval.trials=2", "--set", "eval.max_measurements=30",
                        "--set", "eval.policies=[eig, random]", "--set", "eval.plots=false", "--set", "threads=1",
                        "--set", f"eval.out_dir={t}/ev", "--trace", f"{t}/t.jsonl"], check=True, stdout=subprocess.DEVNULL)
        cls.page = os.path.join(t, "page.html")
        subprocess.run([CDAS, "view", "-q", f"{t}/t.eig.jsonl", f"{t}/t.random.jsonl", "-o", cls.page], check=True)
        with open(f"{t}/t.eig.jsonl") as f:
            lines = [json.loads(l) for l in f]
        cls.header = next(l for l in lines if l["type"] == "trial" and l["trial"] == 1)
        cls.measurements = [l for l in lines if l["type"] == "measurement" and l["trial"] == 1]

    def test_stepping_changes_the_colour_of_the_sensed_cell(self):
        # The first measurement that looks at a cell nobody has looked at: its variance falls.
        seen = set()
        for i, m in enumerate(self.measurements):
            fresh = [c for c in m["cells"] if c not in seen]
            if fresh:
                break
            seen.update(m["cells"])
        cell = fresh[0]
        before, log1 = page_state(self.page, f"trial=1&T={i}&quantity=var&belief=team&probe={cell}")
        after, log2 = page_state(self.page, f"trial=1&T={i + 1}&quantity=var&belief=team&probe={cell}")
        self.assertEqual(before["panels"][0]["T"], i)
        self.assertEqual(after["panels"][0]["T"], i + 1)
        self.assertNotEqual(before["panels"][0]["probe"]["pixel"], after["panels"][0]["probe"]["pixel"])
        for state, log in ((before, log1), (after, log2)):
            self.assertEqual(state["errors"], [])
            self.assertNotRegex(log, r"CONSOLE.*(Uncaught|Error)")

    def test_targets_are_drawn_at_their_true_cells_in_both_policies(self):
        state, log = page_state(self.page, "trial=1&T=5")
        self.assertEqual([p["policy"] for p in state["panels"]], ["eig", "random"])
        for panel in state["panels"]:
            self.assertEqual(sorted(t["cell"] for t in panel["targets"]), sorted(self.header["targets"]))
            for t in panel["targets"]:
                self.assertTrue(is_red(t["pixel"]), (panel["policy"], t))
        self.assertEqual(state["errors"], [])
        self.assertNotRegex(log, r"CONSOLE.*(Uncaught|Error)")

    def test_an_agents_belief_and_the_last_measurement(self):
        state, _ = page_state(self.page, f"trial=1&T={len(self.measurements)}&belief=2")
        self.assertEqual(state["belief"], "2")
        self.assertEqual(state["panels"][0]["T"], len(self.measurements))
        self.assertEqual(state["errors"], [])

    def test_the_page_refers_to_nothing_outside_itself(self):
        with open(self.page) as f:
            text = f.read()
        for pattern in [r"https?://", r"\bsrc\s*=", r"<link\b", r"@import", r"url\(", r"<iframe", r"fetch\(",
                        r"XMLHttpRequest", r"import\s*\("]:
            self.assertIsNone(re.search(pattern, text), pattern)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
