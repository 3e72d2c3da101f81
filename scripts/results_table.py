#!/usr/bin/python3
"""One markdown table from the results.json of several `cdas evaluate` runs: per setting and policy
the censored measurements and cost (every trial counts), the paired difference against the run's
reference (EIG) +- SE, the recovery rate at a few T, and the decision time. A policy that an earlier
file already gave with the same config and trials (EIG in every run of a setting) is listed once.
Usage: /usr/bin/python3 scripts/results_table.py [--T 5,10,20] runs/eval/a/results.json ... > table.md"""
import json
import sys


def setting_name(res):
    c = res["config"]
    g, s, t, cost = c["grid"], c["sensing"], c["team"], c["cost"]
    name = f'{g["rows"]}x{g["cols"]} σ={s["sigma"]:g} k={c["targets"]["k"]} J={t["agents"]}'
    if t["p_drop"] or t["delay_s"]:
        name += f' lossy (p_drop {t["p_drop"]:g}, delay {t["delay_s"]:g} s)'
    name += f' c_s={cost["sensing_s"]:g}'
    return name


def run_identity(res):
    """The config without what does not change a policy's trials (the other policies, the output)."""
    c = json.loads(json.dumps(res["config"]))
    for k in ("policies", "out_dir", "plots"):
        c["eval"].pop(k, None)
    c.pop("threads", None)
    return json.dumps(c, sort_keys=True) + json.dumps(res.get("shard"))


def pm(stat, fmt="{:.2f} ± {:.2f}"):
    if not stat or stat.get("mean") is None:
        return "-"
    return fmt.format(stat["mean"], stat["se"] or 0.0)


def seconds(s):
    if s < 1e-3:
        return f"{s * 1e6:.3g} µs"
    if s < 1:
        return f"{s * 1e3:.3g} ms"
    return f"{s:.3g} s"


def verdict(paired):
    """Resolved at 2 SE: 'better' / 'worse' than the reference, else 'level'."""
    if not paired:
        return ""
    m = paired["censored_measurements"]
    if m["mean"] is None or m["se"] is None:
        return ""
    if m["mean"] < -2 * m["se"]:
        return " (fewer, > 2 SE)"
    if m["mean"] > 2 * m["se"]:
        return " (more, > 2 SE)"
    return ""


def censored(t, M):
    return t["first_recovery"] if t["first_recovery"] is not None else M + 1


def paired_against(res, pol, other):
    """Paired Δ of censored measurements, pol - other, recomputed from the per-trial records."""
    if other not in res["policies"] or pol == other:
        return None
    M = res["max_measurements"]
    a, b = res["policies"][pol]["trials"], res["policies"][other]["trials"]
    mean, se = mean_se([censored(x, M) - censored(y, M) for x, y in zip(a, b)])
    return {"mean": mean, "se": se}


def mean_se(d):
    """Mean and standard error (n - 1 in the variance, as cdas's summarize) of paired differences."""
    n = len(d)
    mean = sum(d) / n
    sd = (sum((x - mean) ** 2 for x in d) / (n - 1)) ** 0.5 if n > 1 else 0.0
    return mean, sd / n ** 0.5


def main(argv):
    Ts = [5, 10, 20]
    paths = []
    i = 0
    while i < len(argv):
        if argv[i] == "--T":
            Ts = [int(x) for x in argv[i + 1].split(",")]
            i += 2
        else:
            paths.append(argv[i])
            i += 1
    head = ("| setting | policy | trials (seed) | recovered | censored measurements | Δ vs EIG, paired | "
            "Δ vs eig_bernoulli, paired | censored cost (s) | Δ cost vs EIG | " +
            " | ".join(f"rec. T={T}" for T in Ts) + " | decision mean |")
    print(head)
    print("|" + "---|" * (10 + len(Ts)))
    listed = set()
    for p in paths:
        with open(p) as f:
            res = json.load(f)
        name = setting_name(res)
        M = res["max_measurements"]
        seed = res["config"]["seed"]
        for pol in res["policy_order"]:
            key = (run_identity(res), pol)
            if key in listed:
                continue
            listed.add(key)
            r = res["policies"][pol]
            paired = r.get("paired")
            rec = r["recovery"]["mean"]
            cells = [
                name, pol, f'{res["trials"]} ({seed})',
                f'{r["measurements_to_recovery"]["recovered_trials"]}/{res["trials"]}',
                pm(r["censored_measurements"]) + f" (≤ {M + 1})",
                (pm(paired["censored_measurements"], "{:+.2f} ± {:.2f}") + verdict(paired)) if paired else "reference",
                pm(paired_against(res, pol, "eig_bernoulli"), "{:+.2f} ± {:.2f}") if pol != "eig_bernoulli" else "-",
                pm(r["censored_cost_s"], "{:.1f} ± {:.1f}"),
                pm(paired["censored_cost_s"], "{:+.1f} ± {:.1f}") if paired else "reference",
            ] + [f"{rec[T]:.2f}" if T < len(rec) else "-" for T in Ts] + [seconds(r["decision_time_s"]["mean"])]
            print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
