#!/usr/bin/env python3
"""Animate one trial of `cdas evaluate --trace`, for papers and talks.

    /usr/bin/python3 scripts/render_trace.py TRACE [TRACE ...] --trial N -o out.gif

Each panel is one trace (one policy) of the same trial, side by side and synchronised by team
measurement: the team's pooled belief as a heat map (its mean, or with --show var its variance),
the true targets (red crosses), each agent's path and position (coloured dots and lines), and the
cells the last measurement sensed (white outlines). A panel's title gives the team measurement T,
the simulated time and the team's cost; it says "recovered at T = n" from the first full recovery
on. -o ends in .gif (Pillow), .mp4 (needs ffmpeg) or .png (one still: --frame, else the last frame).
"""
import argparse
import json
import os
import shutil
import sys

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import animation  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

SCHEMA = "cdas.trace/2"
AGENT_COLOURS = ["#ff7f0e", "#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#8c564b"]


def fail(message):
    print(f"render_trace: {message}", file=sys.stderr)
    sys.exit(2)


def read_trial(path, trial):
    """The header and measurement lines of `trial` in the trace at `path`."""
    header, lines = None, []
    try:
        with open(path) as f:
            for number, text in enumerate(f, 1):
                try:
                    j = json.loads(text)
                except json.JSONDecodeError as e:
                    fail(f"{path}:{number}: not a JSON line ({e})")
                if "type" not in j:
                    fail(f"{path}: a trace without trial headers (written before {SCHEMA}); "
                         "regenerate it with cdas evaluate --trace")
                if j.get("trial") != trial:
                    continue
                if j["type"] == "trial":
                    if j.get("schema") != SCHEMA:
                        fail(f"{path}: trace schema {j.get('schema')!r}, expected {SCHEMA}")
                    header = j
                elif j["type"] == "measurement":
                    lines.append(j)
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    if header is None:
        fail(f"{path}: no trial {trial} in this trace")
    return header, lines


class Panel:
    """One trace's trial, replayed: the pooled belief and the agents' paths after each measurement."""

    def __init__(self, path, trial, show):
        self.header, self.lines = read_trial(path, trial)
        g = self.header["grid"]
        self.rows, self.cols = g["rows"], g["cols"]
        self.policy = self.header["policy"]
        n = self.rows * self.cols
        sigma2 = self.header["sensing"]["sigma"] ** 2
        mean, var = np.full(n, 1.0 / n), np.full(n, sigma2)  # the prior of every belief
        self.frames = [(mean.copy(), var.copy())]
        for line in self.lines:  # the team's pooled estimate: every measurement, in order
            for cell, y in zip(line["cells"], line["y"]):
                gain = var[cell] / (var[cell] + sigma2)
                mean[cell] += gain * (y - mean[cell])
                var[cell] *= 1.0 - gain
            self.frames.append((mean.copy(), var.copy()))
        self.show = show
        self.first_recovery = next((i + 1 for i, l in enumerate(self.lines) if l["recovered"]), None)

    def positions(self, k):
        """Each agent's path (cells) after k team measurements."""
        paths = [[s] for s in self.header["starts"]]
        for line in self.lines[:k]:
            a = line["action"]
            paths[line["agent"]].append(a["row"] * self.cols + a["col"])
        return paths

    def draw(self, ax, k):
        ax.clear()
        k = min(k, len(self.lines))
        mean, var = self.frames[k]
        values = mean if self.show == "mean" else var
        vmax = 1.0 if self.show == "mean" else self.header["sensing"]["sigma"] ** 2
        ax.imshow(values.reshape(self.rows, self.cols), cmap="viridis", vmin=0.0, vmax=vmax,
                  interpolation="nearest")
        for cell in self.header["targets"]:
            ax.plot(cell % self.cols, cell // self.cols, "x", color="red", markersize=12, markeredgewidth=3)
        for agent, path in enumerate(self.positions(k)):
            colour = AGENT_COLOURS[agent % len(AGENT_COLOURS)]
            cols = [c % self.cols for c in path]
            rows = [c // self.cols for c in path]
            ax.plot(cols, rows, "-", color=colour, linewidth=1.5, alpha=0.8)
            ax.plot(cols[-1], rows[-1], "o", color=colour, markersize=9, markeredgecolor="white")
        if k > 0:
            for cell in self.lines[k - 1]["cells"]:
                ax.add_patch(Rectangle((cell % self.cols - 0.5, cell // self.cols - 0.5), 1, 1, fill=False,
                                       edgecolor="white", linewidth=2))
        time_s = self.lines[k - 1]["time_s"] if k > 0 else 0.0
        cost = team_cost(self.lines[:k])
        title = f"{self.policy}: T = {k}, t = {time_s:.0f} s, cost {cost:.0f} s"
        if self.first_recovery is not None and k >= self.first_recovery:
            title += f"\nrecovered at T = {self.first_recovery}"
        elif k == len(self.lines) and self.first_recovery is None:
            title += "\nnot recovered"
        ax.set_title(title, fontsize=10)
        ax.set_xticks([])
        ax.set_yticks([])


def team_cost(lines):
    """The team's cost so far: the sum over agents of each one's latest cost_s."""
    latest = {}
    for line in lines:
        latest[line["agent"]] = line["cost_s"]
    return sum(latest.values())


def main():
    ap = argparse.ArgumentParser(description="Animate one trial of cdas evaluate --trace")
    ap.add_argument("traces", nargs="+", help="trace files (JSON lines) of the same trials, one per policy")
    ap.add_argument("--trial", type=int, default=0)
    ap.add_argument("-o", "--out", required=True, help=".gif, .mp4 or .png")
    ap.add_argument("--show", choices=["mean", "var"], default="mean")
    ap.add_argument("--fps", type=float, default=3.0)
    ap.add_argument("--frame", type=int, help="for .png: the team measurement to draw (default: the last)")
    args = ap.parse_args()
    panels = [Panel(p, args.trial, args.show) for p in args.traces]
    settings = {json.dumps({k: p.header[k] for k in ("grid", "targets", "starts", "seed")}, sort_keys=True) for p in panels}
    if len(settings) > 1:
        fail("the traces are not of the same trial (grid, targets, starts or seed differ)")
    frames = max(len(p.lines) for p in panels) + 1
    fig, axes = plt.subplots(1, len(panels), figsize=(3.6 * len(panels), 3.9), squeeze=False)
    axes = axes[0]

    def draw(k):
        for panel, ax in zip(panels, axes):
            panel.draw(ax, k)
        return list(axes)

    ext = os.path.splitext(args.out)[1].lower()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    if ext == ".png":
        draw(frames - 1 if args.frame is None else max(0, min(args.frame, frames - 1)))
        fig.tight_layout()
        fig.savefig(args.out, dpi=110)
    elif ext in (".gif", ".mp4"):
        if ext == ".mp4" and shutil.which("ffmpeg") is None:
            fail("an .mp4 needs ffmpeg (Debian: apt-get install ffmpeg); write a .gif instead")
        fig.tight_layout()
        anim = animation.FuncAnimation(fig, draw, frames=frames, interval=1000.0 / args.fps, blit=False)
        writer = animation.PillowWriter(fps=args.fps) if ext == ".gif" else animation.FFMpegWriter(fps=args.fps)
        anim.save(args.out, writer=writer, dpi=90)
    else:
        fail(f"-o {args.out}: expected a .gif, .mp4 or .png file")
    print(f"{args.out}: trial {args.trial}, {frames} frames, {', '.join(p.policy for p in panels)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
