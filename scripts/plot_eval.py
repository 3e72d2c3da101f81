#!/usr/bin/python3
"""Plots of a `cdas evaluate` run: recovery.png (full-recovery rate vs T, +/- SE bands),
cost.png (measurements and total cost in seconds to full recovery per policy, +/- SE) and
recovery_by_cost.png (full-recovery rate within a team-cost budget, scripts/recovery_by_cost.py).
Usage: /usr/bin/python3 scripts/plot_eval.py runs/x/results.json runs/x"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import recovery_by_cost  # noqa: E402


def title_of(cfg):
    g, s = cfg["grid"], cfg["sensing"]
    t = f'{g["rows"]}x{g["cols"]}, sigma={s["sigma"]:g}, k={cfg["targets"]["k"]}, J={cfg["team"]["agents"]}'
    if cfg["cost"]["sensing_s"]:
        t += f', c_s={cfg["cost"]["sensing_s"]:g} s'
    return t


def main(results_path, out_dir):
    with open(results_path) as f:
        res = json.load(f)
    cfg, order = res["config"], res["policy_order"]
    n = res["trials"]

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for name in order:
        r = res["policies"][name]["recovery"]
        T = list(range(len(r["mean"])))
        lo = [m - s for m, s in zip(r["mean"], r["se"])]
        hi = [m + s for m, s in zip(r["mean"], r["se"])]
        line, = ax.plot(T, r["mean"], label=name, linewidth=1.8)
        ax.fill_between(T, lo, hi, color=line.get_color(), alpha=0.2, linewidth=0)
    ax.set_xlabel("number of measurements (T)")
    ax.set_ylabel("full recovery rate")
    ax.set_ylim(-0.03, 1.03)
    ax.set_xlim(0, res["max_measurements"])
    ax.grid(alpha=0.3)
    ax.set_title(f"{title_of(cfg)}; mean ± SE over {n} trials", fontsize=10)
    ax.legend()
    fig.tight_layout()
    fig.savefig(f"{out_dir}/recovery.png", dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(9.6, 4.0))
    # Censored: a trial that never recovers counts as max_measurements + 1 and the cost it spent.
    for ax, key, label in ((axes[0], "censored_measurements", "measurements to full recovery (censored)"),
                           (axes[1], "censored_cost_s", "team cost to full recovery, censored (s)")):
        means, ses, notes = [], [], []
        for name in order:
            st = res["policies"][name][key]
            means.append(st["mean"] if st["mean"] is not None else 0.0)
            ses.append(st["se"] or 0.0)
            notes.append(f'{res["policies"][name]["measurements_to_recovery"]["recovered_trials"]}/{n}')
        x = range(len(order))
        bars = ax.bar(x, means, yerr=ses, capsize=4, color=[f"C{i}" for i in x], alpha=0.85)
        for b, note in zip(bars, notes):
            ax.annotate(note, (b.get_x() + b.get_width() / 2, b.get_height()), ha="center", va="bottom",
                        fontsize=8, xytext=(0, 3), textcoords="offset points")
        ax.set_xticks(list(x))
        ax.set_xticklabels(order, rotation=35, ha="right", fontsize=8)
        ax.set_ylabel(label)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(f"{title_of(cfg)}; mean ± SE over all trials, a trial that never recovers counted at max + 1 (recovered/trials on bars)", fontsize=10)
    fig.tight_layout()
    fig.savefig(f"{out_dir}/cost.png", dpi=120)
    plt.close(fig)

    recovery_by_cost.plot(res, f"{out_dir}/recovery_by_cost.png", title_of(cfg))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
