#!/usr/bin/python3
"""Where oneDNN's time goes: reads ONEDNN_VERBOSE=1 output (stdin or files) and sums the time of
every executed primitive by kind, implementation, propagation and shape, convolutions apart from
the reorders around them (which `cdas bench --profile` can only count inside each convolution).

    ONEDNN_VERBOSE=1 build/bin/cdas bench --tests decision --grid 8x8 --policies das --reps 1 -t 1 \\
        | /usr/bin/python3 scripts/onednn_profile.py

Prints a markdown table, largest first, and the ISA oneDNN reported. oneDNN's own timing adds a
little to each call; use the shares, not the absolute times, next to an unprofiled run.
"""
import argparse
import collections
import sys


def parse(lines):
    isa = None
    totals = collections.defaultdict(lambda: [0, 0.0])  # key -> [calls, ms]
    for line in lines:
        if not (line.startswith("onednn_verbose,") or line.startswith("dnnl_verbose,")):
            continue
        f = line.rstrip("\n").split(",")
        if len(f) > 3 and f[1] == "info" and f[2] == "cpu" and f[3].startswith("isa:"):
            isa = f[3][4:]
            continue
        if len(f) < 11 or f[1] != "exec":
            continue
        try:
            ms = float(f[-1])
        except ValueError:
            continue
        kind, impl, prop, shape = f[3], f[4], f[5], f[-2]
        if kind == "reorder":
            # the memory formats say what was reordered into what: src -> dst
            mem = f[6].split(" ")
            shape = " -> ".join(m.split(":")[-2] if ":" in m else m for m in mem) + " " + shape
        t = totals[(kind, impl, prop, shape)]
        t[0] += 1
        t[1] += ms
    return isa, totals


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("files", nargs="*", help="ONEDNN_VERBOSE logs (default: stdin)")
    ap.add_argument("--top", type=int, default=25, help="rows to print (default 25; the rest are summed)")
    a = ap.parse_args()
    lines = (l for p in a.files for l in open(p)) if a.files else sys.stdin
    isa, totals = parse(lines)
    if not totals:
        sys.exit("onednn_profile.py: no 'onednn_verbose,exec' lines (was ONEDNN_VERBOSE=1 set?)")
    total = sum(t[1] for t in totals.values())
    by_kind = collections.defaultdict(float)
    for (kind, *_), t in totals.items():
        by_kind[kind] += t[1]
    print(f"oneDNN ISA: {isa or 'not reported'}; {total:.1f} ms in primitives: " +
          ", ".join(f"{k} {v:.1f} ms ({100 * v / total:.0f}%)" for k, v in sorted(by_kind.items(), key=lambda kv: -kv[1])))
    print()
    print("| primitive | implementation | propagation | shape | calls | ms | % |")
    print("|---|---|---|---|---|---|---|")
    rows = sorted(totals.items(), key=lambda kv: -kv[1][1])
    for (kind, impl, prop, shape), (calls, ms) in rows[:a.top]:
        print(f"| {kind} | {impl} | {prop} | {shape} | {calls} | {ms:.2f} | {100 * ms / total:.1f} |")
    rest = rows[a.top:]
    if rest:
        ms = sum(t[1] for _, t in rest)
        print(f"| {len(rest)} others | | | | {sum(t[0] for _, t in rest)} | {ms:.2f} | {100 * ms / total:.1f} |")


if __name__ == "__main__":
    main()
