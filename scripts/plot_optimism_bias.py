#!/usr/bin/python3
"""Draws optimism_bias.json (cdas explain optimism-bias) as a PNG: for each drawn decision, the
belief means Diffuser generated for the next frames (top row) beside the agent's real belief
after the same number of executed measurements (bottom row). Red x: the true target; white
triangle: the agent's cell for the planned (top) or executed (bottom) action."""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(src, out, max_frames=6):
    with open(src) as f:
        j = json.load(f)
    rows, cols = j["grid"]
    decisions = j["decisions"]
    if not decisions:
        sys.exit("optimism_bias.json has no decisions")
    frames = min(max_frames, max(len(d["generated_means"]) for d in decisions))
    fig, axes = plt.subplots(2 * len(decisions), frames, figsize=(1.9 * frames, 2.0 * 2 * len(decisions)),
                             squeeze=False)
    targets = [(t // cols, t % cols) for t in j["targets"]]
    for i, d in enumerate(decisions):
        for kind, grid_rows, acts in (("generated", d["generated_means"], d["planned"]),
                                      ("real", d["real_means"], d["executed"])):
            r = 2 * i + (0 if kind == "generated" else 1)
            for h in range(frames):
                ax = axes[r][h]
                ax.set_xticks([])
                ax.set_yticks([])
                if h >= len(grid_rows):
                    ax.axis("off")
                    continue
                img = np.asarray(grid_rows[h], dtype=float).reshape(rows, cols)
                ax.imshow(img, vmin=0.0, vmax=1.0, cmap="viridis", aspect="auto")
                for (tr, tc) in targets:
                    ax.plot(tc, tr, "rx", markersize=8, mew=2)
                if h < len(acts):
                    ar, ac, _ = acts[h]
                    ax.plot(ac, ar, "w^", markersize=6)
                if h == 0:
                    ax.set_ylabel(f"t={d['t']}\n{kind}", fontsize=8)
                if i == 0 and kind == "generated":
                    ax.set_title("s_t (inpainted)" if h == 0 else f"after {h} action(s)", fontsize=8)
    s = j["summary"]
    fig.suptitle(
        f"Diffuser optimism bias, {rows}x{cols}, sigma={j['sigma']}, trial {j['trial']}: mean belief at the target "
        f"generated {s['generated_mean_at_target']:.2f} vs real {s['real_mean_at_target']:.2f}; "
        f"peak {s['generated_peak_mean']:.2f} vs {s['real_peak_mean']:.2f}", fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
