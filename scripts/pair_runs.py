#!/usr/bin/python3
"""Paired differences between policies of different `cdas evaluate` runs over the same trials, for
example D-AS with round-0 and round-1 models: the runs must share seed, trial count and setting
(grid, sensing, targets, team, cost, recovery, max_measurements), and a policy that both ran must
have the same per-trial record (EIG is deterministic given the trial), which checks that the
trials really are the same. Censored as in `cdas evaluate`: a trial that never recovers counts
max_measurements + 1 measurements and the cost it spent.
Usage: /usr/bin/python3 scripts/pair_runs.py BASE.json:POLICY OTHER.json:POLICY [OTHER2.json:POLICY ...]
Prints one markdown row per OTHER: its mean and the paired Δ (OTHER - BASE) ± SE."""
import json
import math
import sys

SETTING_KEYS = ["seed", "grid", "sensing", "targets", "team", "cost", "recovery"]


def load(arg):
    path, _, policy = arg.rpartition(":")
    if not path:
        sys.exit(f"pair_runs: '{arg}': expected RESULTS.json:POLICY")
    with open(path) as f:
        res = json.load(f)
    if policy not in res["policies"]:
        sys.exit(f"pair_runs: {path} has no policy '{policy}' (it has {', '.join(res['policies'])})")
    return path, policy, res


def censored(res, policy):
    cap = res["max_measurements"] + 1
    out = []
    for t in res["policies"][policy]["trials"]:
        rec = t["first_recovery"] is not None
        out.append((t["trial"], t["first_recovery"] if rec else cap,
                    t["cost_to_recovery_s"] if rec else t["cost_at_end_s"]))
    return sorted(out)


def same_trials(a, b, pa, pb):
    for k in SETTING_KEYS:
        if a["config"].get(k) != b["config"].get(k):
            sys.exit(f"pair_runs: {pa} and {pb} differ in '{k}': not the same trials")
    if a["trials"] != b["trials"] or a["max_measurements"] != b["max_measurements"]:
        sys.exit(f"pair_runs: {pa} and {pb} differ in trials or max_measurements")
    for p in set(a["policies"]) & set(b["policies"]):
        if p in ("das", "cdas", "iql", "diffusion_policy", "diffuser"):
            continue  # learned policies differ by their models
        if censored(a, p) != censored(b, p):
            sys.exit(f"pair_runs: policy '{p}' differs between {pa} and {pb}: not the same trials")


def mean_se(xs):
    n = len(xs)
    m = sum(xs) / n
    var = sum((x - m) ** 2 for x in xs) / (n - 1) if n > 1 else 0.0
    return m, math.sqrt(var / n)


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    pa, pol_a, a = load(argv[1])
    base = censored(a, pol_a)
    print("| run | policy | trials | censored measurements | Δ measurements vs base, paired | censored cost (s) | Δ cost vs base, paired |")
    print("|---|---|---|---|---|---|---|")
    m, s = mean_se([x[1] for x in base])
    c, cs = mean_se([x[2] for x in base])
    print(f"| {pa} (base) | {pol_a} | {len(base)} | {m:.2f} ± {s:.2f} | - | {c:.1f} ± {cs:.1f} | - |")
    for arg in argv[2:]:
        pb, pol_b, b = load(arg)
        same_trials(a, b, pa, pb)
        other = censored(b, pol_b)
        if [x[0] for x in other] != [x[0] for x in base]:
            sys.exit(f"pair_runs: {pb} ran other trials than {pa}")
        m, s = mean_se([x[1] for x in other])
        c, cs = mean_se([x[2] for x in other])
        dm, dms = mean_se([o[1] - x[1] for o, x in zip(other, base)])
        dc, dcs = mean_se([o[2] - x[2] for o, x in zip(other, base)])
        mark = " (fewer, > 2 SE)" if dm < -2 * dms else " (more, > 2 SE)" if dm > 2 * dms else ""
        print(f"| {pb} | {pol_b} | {len(other)} | {m:.2f} ± {s:.2f} | {dm:+.2f} ± {dms:.2f}{mark} | {c:.1f} ± {cs:.1f} | {dc:+.1f} ± {dcs:.1f} |")


if __name__ == "__main__":
    main(sys.argv)
