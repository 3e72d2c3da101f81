#!/usr/bin/env python3
"""One agent's censored cost at another sensing time c_s, from a results.json of the same trials.

With one agent, EIG and CD-AS (nu - lambda * travel, or the plan gain) choose as at c_s = 0: none of
them looks at the sensing time. So a trial's cost at c_s is its cost in the run (travel, plus the run's
own sensing time per measurement) plus (c_s - the run's c_s) per measurement taken, max_measurements
when the trial never recovered. Not for teams: there the sensing time changes the order of events.

Usage: /usr/bin/python3 scripts/cost_with_sensing.py RESULTS.json C_S [REFERENCE]
Prints each policy's censored cost at C_S, mean ± SE, and its paired difference to REFERENCE (eig).
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results_table import mean_se  # noqa: E402  (one definition of the paired SE)


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    path, cs = sys.argv[1], float(sys.argv[2])
    reference = sys.argv[3] if len(sys.argv) == 4 else "eig"
    with open(path) as f:
        j = json.load(f)
    if j["config"]["team"]["agents"] != 1:
        sys.exit(f"{path}: {j['config']['team']['agents']} agents; this holds for one agent only")
    run_cs = float(j["config"]["cost"]["sensing_s"])
    m = j["max_measurements"]
    if reference not in j["policies"]:
        sys.exit(f"{path}: no policy '{reference}' (it ran {', '.join(j['policy_order'])})")

    def cost(t):  # the censored cost: to the first recovery, else to the last measurement
        if t["first_recovery"] is not None:  # null when never recovered, as results_table.censored reads it
            return t["cost_to_recovery_s"] + (cs - run_cs) * t["first_recovery"]
        return t["cost_at_end_s"] + (cs - run_cs) * m

    def costs(policy):
        return [cost(t) for t in j["policies"][policy]["trials"]]

    ref = costs(reference)
    for policy in j["policy_order"]:
        c = costs(policy)
        mean, se = mean_se(c)
        dmean, dse = mean_se([a - b for a, b in zip(c, ref)])
        print(f"{policy}: {mean:.1f} ± {se:.1f} s at c_s = {cs:g}; vs {reference} {dmean:+.1f} ± {dse:.1f}")


if __name__ == "__main__":
    main()
