#!/usr/bin/python3
"""How many trials each policy has fully recovered within a cost budget, from a results.json.

The censored cost charges a trial that never recovers only the cost it spent. At c_s = 0 the cost is
travel alone, so a policy that barely moves looks cheap whether or not it finds the targets. The
recovery rate within a budget B (seconds of team cost) counts a trial only when its first full
recovery came at a cost <= B; a policy that does not move and does not recover scores nothing.

Usage: /usr/bin/python3 scripts/recovery_by_cost.py RESULTS.json BUDGET_S [REFERENCE] [--plot OUT.png]
Prints each policy's rate within BUDGET_S, mean ± SE over all trials, and its paired difference to
REFERENCE (default: the run's eval.reference) on the same trials; --plot also draws the rate against
the budget, from 0 to the largest cost any trial reached.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results_table import mean_se, setting_name  # noqa: E402  (one paired SE, one setting label)


def within(trials, budget):
    """1 for each trial fully recovered at a cost of at most `budget` seconds, else 0."""
    return [1.0 if t["first_recovery"] is not None and t["cost_to_recovery_s"] <= budget else 0.0 for t in trials]


def max_cost(res):
    return max(max(t["cost_at_end_s"] for t in p["trials"]) for p in res["policies"].values())


def plot(res, out_path, title=""):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    top = max_cost(res) or 1.0
    budgets = [top * i / 200 for i in range(201)]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for name in res["policy_order"]:
        trials = res["policies"][name]["trials"]
        rates = [sum(within(trials, b)) / len(trials) for b in budgets]
        ax.plot(budgets, rates, label=name, linewidth=1.8)
    ax.set_xlabel("team cost budget B (s)")
    ax.set_ylabel("full recovery within B")
    ax.set_ylim(-0.03, 1.03)
    ax.set_xlim(0, top)
    ax.grid(alpha=0.3)
    ax.set_title(f"{title}{'; ' if title else ''}over {res['trials']} trials", fontsize=10)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out_path, dpi=120)
    plt.close(fig)


def main(argv):
    out = None
    if "--plot" in argv:
        i = argv.index("--plot")
        if i + 1 >= len(argv):
            sys.exit("--plot: expected an output .png path")
        out = argv[i + 1]
        argv = argv[:i] + argv[i + 2:]
    if len(argv) not in (2, 3):
        sys.exit(__doc__)
    path = argv[0]
    try:
        budget = float(argv[1])
    except ValueError:
        sys.exit(f"BUDGET_S: expected seconds of team cost, got '{argv[1]}'")
    with open(path) as f:
        res = json.load(f)
    reference = argv[2] if len(argv) == 3 else res["reference"]
    if reference not in res["policies"]:
        sys.exit(f"{path}: no policy '{reference}' (it ran {', '.join(res['policy_order'])})")
    ref = within(res["policies"][reference]["trials"], budget)
    for policy in res["policy_order"]:
        hit = within(res["policies"][policy]["trials"], budget)
        mean, se = mean_se(hit)
        if policy == reference:
            print(f"{policy}: {mean:.2f} ± {se:.2f} within {budget:g} s (reference)")
            continue
        dmean, dse = mean_se([a - b for a, b in zip(hit, ref)])
        print(f"{policy}: {mean:.2f} ± {se:.2f} within {budget:g} s; vs {reference} {dmean:+.2f} ± {dse:.2f}")
    if out:
        plot(res, out, setting_name(res))


if __name__ == "__main__":
    main(sys.argv[1:])
