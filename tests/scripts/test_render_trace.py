#!/usr/bin/python3
"""render_trace.py on a real trace of two policies of a team: a GIF with one frame per team
measurement of the longer trial plus the start, a still, and clear refusals of a trace without its
trial headers and of traces of different trials. Usage: test_render_trace.py CDAS SCRIPTS_DIR"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

from PIL import Image

CDAS, SCRIPTS = sys.argv[1], sys.argv[2]
PY = "/usr/bin/python3"


def render(*args):
    return subprocess.run([PY, os.path.join(SCRIPTS, "render_trace.py"), *args], capture_output=True, text=True)


class RenderTrace(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.trace = os.path.join(cls.tmp.name, "t.jsonl")
        subprocess.run([CDAS, "evaluate", "-q", "--set", "grid.rows=6", "--set", "grid.cols=6", "--set", "team.agents=2",
                        "--set", "targets.k=2", "--set", "eval.trials=2", "--set", "eval.max_measurements=12",
                        "--set", "eval.policies=[eig, random]", "--set", "eval.plots=false", "--set", "threads=1",
                        "--set", f"eval.out_dir={cls.tmp.name}/ev", "--trace", cls.trace], check=True, stdout=subprocess.DEVNULL)
        cls.eig, cls.random = (os.path.join(cls.tmp.name, f"t.{p}.jsonl") for p in ("eig", "random"))

    def measurements(self, path, trial):
        with open(path) as f:
            return sum(1 for l in f if json.loads(l)["type"] == "measurement" and json.loads(l)["trial"] == trial)

    def test_a_gif_of_both_policies_side_by_side(self):
        out = os.path.join(self.tmp.name, "a.gif")
        r = render(self.eig, self.random, "--trial", "1", "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        frames = max(self.measurements(self.eig, 1), self.measurements(self.random, 1)) + 1
        with Image.open(out) as gif:
            self.assertEqual(gif.n_frames, frames)
            self.assertGreater(gif.size[0], 1.8 * gif.size[1])  # two panels side by side
        self.assertIn("eig, random", r.stdout)

    def test_a_still(self):
        out = os.path.join(self.tmp.name, "still.png")
        r = render(self.eig, "--trial", "0", "--frame", "3", "--show", "var", "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_refusals_name_the_problem(self):
        old = os.path.join(self.tmp.name, "old.jsonl")
        with open(self.eig) as f, open(old, "w") as g:
            for line in f:
                j = json.loads(line)
                if j["type"] == "measurement":
                    del j["type"]
                    g.write(json.dumps(j) + "\n")
        r = render(old, "-o", os.path.join(self.tmp.name, "x.gif"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("regenerate it with cdas evaluate --trace", r.stderr)
        r = render(self.eig, "--trial", "7", "-o", os.path.join(self.tmp.name, "x.gif"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("no trial 7", r.stderr)
        r = render(self.eig, "-o", os.path.join(self.tmp.name, "x.bmp"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("expected a .gif, .mp4 or .png", r.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
