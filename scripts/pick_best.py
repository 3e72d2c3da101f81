#!/usr/bin/python3
"""The choice among tuning runs whose policy needed the fewest censored measurements (mean over the
run's trials, every trial counted). Prints the winning label; ties go to the first one given.
Usage: /usr/bin/python3 scripts/pick_best.py [--policy das] LABEL=runs/x/results.json LABEL=... """
import argparse
import json
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", default="das")
    ap.add_argument("runs", nargs="+", metavar="LABEL=RESULTS_JSON")
    args = ap.parse_args()
    best = None
    for arg in args.runs:
        label, sep, path = arg.partition("=")
        if not sep or not label or not path:
            sys.exit(f"pick_best: '{arg}' is not LABEL=path/to/results.json")
        try:
            with open(path) as f:
                policies = json.load(f)["policies"]
        except (OSError, ValueError, KeyError) as e:
            sys.exit(f"pick_best: {path}: cannot read the policies of a results.json ({e})")
        if args.policy not in policies:
            sys.exit(f"pick_best: {path} has no policy '{args.policy}' (it has {', '.join(policies)})")
        mean = policies[args.policy]["censored_measurements"]["mean"]
        print(f"pick_best: {label}: {args.policy} {mean:.3f} censored measurements", file=sys.stderr)
        if best is None or mean < best[1]:
            best = (label, mean)
    print(best[0])


if __name__ == "__main__":
    main()
