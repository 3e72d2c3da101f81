#!/usr/bin/python3
"""The table of experiments/gain_inputs/shipped.sh: per setting, censored team measurements of
eig_bernoulli, eig_rollout, Algorithm 1 with the paper's models and with the gain-map models, and D-AS
as each config ships it, with paired differences on the same trials. A trial that never recovers
counts max_measurements + 1.

usage: table.py RUNS_DIR   (runs/gain_inputs/shipped_seed<S>)
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from results_table import censored as censored_trial, mean_se  # noqa: E402  (one censoring, one SE)


def load(root, run):
    path = os.path.join(root, run, "results.json")
    return json.load(open(path)) if os.path.exists(path) else None


def censored(results, policy):
    M = results["max_measurements"]
    return [censored_trial(t, M) for t in sorted(results["policies"][policy]["trials"], key=lambda t: t["trial"])]


def fmt(v):
    if v is None:
        return "—"
    m, se = mean_se(v)
    return f"{m:.2f} ± {se:.2f}"


def paired(a, b, share=False):
    if a is None or b is None:
        return "—"
    d = [x - y for x, y in zip(a, b)]
    m, se = mean_se(d)
    tag = " (fewer)" if m + 2 * se < 0 else " (more)" if m - 2 * se > 0 else ""
    pct = f", {100 * -m / mean_se(b)[0]:.1f}% fewer" if share and m < 0 else ""
    return f"{m:+.2f} ± {se:.2f}{tag}{pct}"


def decision_ms(results, policy="das"):
    return f"{1000 * results['policies'][policy]['decision_time_s']['mean']:.0f} ms"


def main():
    root = sys.argv[1]
    settings = sorted({d[: -len("_gain")] for d in os.listdir(root) if d.endswith("_gain")})
    print("| setting | trials (seed) | eig_bernoulli | eig_rollout | Algorithm 1, paper | Algorithm 1, gain maps | "
          "gain − paper | Algorithm 1, gain − eig_bernoulli | D-AS as shipped, paper | D-AS as shipped, gain maps | "
          "D-AS, gain − eig_bernoulli | decision: Algorithm 1 / D-AS, gain |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for s in settings:
        gain = load(root, f"{s}_gain")
        paper_alg1, gain_alg1, paper_das = (load(root, f"{s}_{r}") for r in ("paper_alg1", "gain_alg1", "paper_das"))
        if gain is None or paper_alg1 is None:
            continue
        eigb, roll = censored(gain, "eig_bernoulli"), censored(gain, "eig_rollout")
        ships_alg1 = gain_alg1 is None and abs(gain["config"]["planner"]["das"]["return_weight"] - 1) < 1e-12
        a1_paper = censored(paper_alg1, "das")
        a1_gain = censored(gain, "das") if ships_alg1 else censored(gain_alg1, "das") if gain_alg1 else None
        das_gain = None if ships_alg1 else censored(gain, "das")
        das_paper = censored(paper_das, "das") if paper_das else None
        seed = gain["config"]["seed"]
        times = f"{decision_ms(gain)} (D-AS is Algorithm 1)" if ships_alg1 else \
            f"{decision_ms(gain_alg1) if gain_alg1 else '—'} / {decision_ms(gain)}"
        print(f"| {s} | {len(eigb)} ({seed}) | {fmt(eigb)} | {fmt(roll)} | {fmt(a1_paper)} | {fmt(a1_gain)} | "
              f"{paired(a1_gain, a1_paper)} | {paired(a1_gain, eigb)} | {fmt(das_paper)} | {fmt(das_gain)} | "
              f"{paired(das_gain, eigb, share=True)} | {times} |")


if __name__ == "__main__":
    main()
