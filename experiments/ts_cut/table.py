#!/usr/bin/python3
"""The table of experiments/ts_cut/run.sh: per setting, censored team measurements of EIG,
eig_bernoulli and TS under both cuts, and TS's paired differences (same trials) against the
absolute cut and against eig_bernoulli. A trial that never recovers counts max_measurements + 1.

usage: table.py RUNS_DIR   (the folder of <config>_relative and <config>_absolute results)
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from results_table import censored as censored_trial, mean_se  # noqa: E402  (one censoring, one SE)


def censored(results, policy):
    M = results["max_measurements"]
    return [censored_trial(t, M) for t in sorted(results["policies"][policy]["trials"], key=lambda t: t["trial"])]


def fmt(v):
    m, se = mean_se(v)
    return f"{m:.2f} ± {se:.2f}"


def paired(a, b):
    d = [x - y for x, y in zip(a, b)]
    m, se = mean_se(d)
    tag = " (fewer)" if m + 2 * se < 0 else " (more)" if m - 2 * se > 0 else ""
    return f"{m:+.2f} ± {se:.2f}{tag}"


def main():
    root = sys.argv[1]
    names = sorted({d.rsplit("_", 1)[0] for d in os.listdir(root) if d.endswith(("_relative", "_absolute"))},
                   key=lambda n: (n.split("_")[0], n))
    print("| setting | trials (seed) | EIG | eig_bernoulli | TS, absolute cut | TS, relative cut | relative − absolute | relative − eig_bernoulli |")
    print("|---|---|---|---|---|---|---|---|")
    for n in names:
        rel_path, abs_path = (os.path.join(root, f"{n}_{c}", "results.json") for c in ("relative", "absolute"))
        if not (os.path.exists(rel_path) and os.path.exists(abs_path)):
            continue
        rel, ab = json.load(open(rel_path)), json.load(open(abs_path))
        eig, eigb, ts_r = censored(rel, "eig"), censored(rel, "eig_bernoulli"), censored(rel, "ts")
        ts_a = censored(ab, "ts")
        seed = rel["config"]["seed"]
        print(f"| {n} | {len(ts_r)} ({seed}) | {fmt(eig)} | {fmt(eigb)} | {fmt(ts_a)} | {fmt(ts_r)} | "
              f"{paired(ts_r, ts_a)} | {paired(ts_r, eigb)} |")


if __name__ == "__main__":
    main()
