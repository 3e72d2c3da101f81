#!/usr/bin/python3
"""Paired differences across evaluations, as one horizontal bar chart: each row is OTHER - BASE in
censored measurements over the trials both ran (mean ± SE; the whisker is 2 SE), optionally as a
percentage of BASE's mean. The two runs may be different results.json files of the same trials (the
same seed and trial ids, which is checked), so a policy can be paired with a reference run elsewhere.
Usage: /usr/bin/python3 scripts/plot_paired.py [--percent] [--goal X] [--title T] --out fig.png \\
           'label|BASE_RUN:policy|OTHER_RUN:policy' ...
       (a RUN is a results.json or its folder)"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results_table import censored, mean_se  # noqa: E402  (one definition of both, shared with the table)


def load(spec):
    path, _, policy = spec.rpartition(":")
    if os.path.isdir(path):
        path = os.path.join(path, "results.json")
    with open(path) as f:
        res = json.load(f)
    if policy not in res["policies"]:
        sys.exit(f"{path}: no policy '{policy}' (it ran {', '.join(res['policies'])})")
    M = res["max_measurements"]
    trials = {t["trial"]: censored(t, M) for t in res["policies"][policy]["trials"]}
    return path, res["config"]["seed"], trials


def paired(base_spec, other_spec):
    bp, bseed, base = load(base_spec)
    op, oseed, other = load(other_spec)
    if bseed != oseed:
        sys.exit(f"{op} ran seed {oseed}, {bp} seed {bseed}: not the same trials")
    common = sorted(set(base) & set(other))
    if len(common) < 2:
        sys.exit(f"{bp} and {op} share {len(common)} trials")
    mean, se = mean_se([other[i] - base[i] for i in common])
    n = len(common)
    base_mean = sum(base[i] for i in common) / n
    return mean, se, base_mean, n


def main(argv):
    out, title, percent, goal, rows = None, "", False, None, []
    i = 0
    while i < len(argv):
        if argv[i] == "--out":
            out, i = argv[i + 1], i + 2
        elif argv[i] == "--title":
            title, i = argv[i + 1], i + 2
        elif argv[i] == "--goal":
            goal, i = float(argv[i + 1]), i + 2
        elif argv[i] == "--percent":
            percent, i = True, i + 1
        else:
            parts = argv[i].split("|")
            if len(parts) != 3:
                sys.exit(f"'{argv[i]}': expected 'label|BASE_RUN:policy|OTHER_RUN:policy'")
            rows.append(parts)
            i += 1
    if not out or not rows:
        sys.exit(__doc__)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels, means, ses = [], [], []
    for label, base, other in rows:
        mean, se, base_mean, n = paired(base, other)
        scale = 100.0 / base_mean if percent else 1.0
        labels.append(f"{label} (n={n})")
        means.append(mean * scale)
        ses.append(se * scale)
        print(f"{label}: {mean:+.2f} ± {se:.2f} over {n} trials ({100 * mean / base_mean:+.1f}% of {base_mean:.2f})")
    fig, ax = plt.subplots(figsize=(9, 0.45 * len(rows) + 1.4))
    y = list(range(len(rows)))[::-1]
    colors = ["tab:green" if m + 2 * s < 0 else "tab:red" if m - 2 * s > 0 else "tab:gray" for m, s in zip(means, ses)]
    ax.barh(y, means, xerr=[2 * s for s in ses], color=colors, alpha=0.8, capsize=3)
    ax.errorbar(means, y, xerr=ses, fmt="none", ecolor="black", elinewidth=5)
    ax.axvline(0, color="black", linewidth=0.8)
    if goal is not None:
        ax.axvline(goal, color="tab:blue", linestyle="--", linewidth=1, label=f"goal: {goal:g}")
        ax.legend(loc="lower right")
    ax.set_yticks(y)
    ax.set_yticklabels(labels)
    ax.set_xlabel("paired Δ censored measurements" + (" (% of the reference)" if percent else "") +
                  "\nthick: ± SE, whisker: ± 2 SE; green / red: fewer / more beyond 2 SE")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(sys.argv[1:])
