#!/usr/bin/python3
"""Start-up time and peak memory of the cdas commands that load no model.

Each command runs once untimed, then --reps times; the table gives the wall time (mean ± std) and
the child's peak resident memory (maximum over the repetitions), as markdown, CSV or JSON.
The inputs (a tiny episode file, two evaluation shards) are made first in a temporary folder.

    /usr/bin/python3 scripts/bench_startup.py [--cdas build/bin/cdas] [--reps 10] [-o md|csv|json]
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def run_once(argv, cwd):
    start = time.perf_counter()
    proc = subprocess.Popen(argv, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    seconds = time.perf_counter() - start
    proc.returncode = os.waitstatus_to_exitcode(status)
    err = proc.stderr.read().decode(errors="replace")
    proc.stderr.close()
    if proc.returncode != 0:
        sys.exit(f"bench_startup: {' '.join(argv)} exited {proc.returncode}:\n{err}")
    return seconds, usage.ru_maxrss / 1024.0  # ru_maxrss is in KiB on Linux


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cdas", default="build/bin/cdas")
    ap.add_argument("--reps", type=int, default=10)
    ap.add_argument("-o", "--output", choices=["md", "csv", "json"], default="md")
    a = ap.parse_args()
    cdas = os.path.abspath(a.cdas)
    torch_part = os.path.join(os.path.dirname(cdas), "cdas-torch")
    work = tempfile.mkdtemp(prefix="cdas_startup_")
    small = ["--set", "grid.rows=1", "--set", "grid.cols=16", "--set", "threads=1"]
    ev = ["evaluate", "-q", *small, "--set", "eval.trials=2", "--set", "eval.max_measurements=2",
          "--set", "eval.policies=[eig,random]", "--set", "eval.plots=false"]
    setup = [
        [cdas, "generate", "-q", *small, "--set", "data.episodes=8", "--set", "data.steps=8", "--shard", "0/2",
         "-o", "a.h5"],
        [cdas, "generate", "-q", *small, "--set", "data.episodes=8", "--set", "data.steps=8", "--shard", "1/2",
         "-o", "b.h5"],
        [cdas, *ev, "--set", "eval.out_dir=ev", "--shard", "0/2"],
        [cdas, *ev, "--set", "eval.out_dir=ev", "--shard", "1/2"],
    ]
    for argv in setup:
        subprocess.run(argv, cwd=work, check=True, stdout=subprocess.DEVNULL)
    cases = [
        ("cdas --help", [cdas, "--help"]),
        ("cdas config", [cdas, "config"]),
        ("cdas policies", [cdas, "policies"]),
        ("cdas evaluate (eig, random; 2 trials x 2 measurements; no plots)", [cdas, *ev, "--set", "eval.out_dir=ev_full"]),
        ("cdas merge", [cdas, "merge", "a.h5", "b.h5", "-o", "merged.h5"]),
        ("cdas merge-eval", [cdas, "merge-eval", "ev/shard0of2", "ev/shard1of2", "-o", "ev_merged"]),
        ("cdas compare", [cdas, "compare", "ev_full:eig", "ev_full:random"]),
        ("cdas select", [cdas, "select", "a.h5", "-o", "sel.h5", "--recovered-within", "4", "--overwrite"]),
        ("cdas-torch --help (loads LibTorch)", [torch_part, "--help"]),
    ]
    rows = []
    for name, argv in cases:
        times, peaks = [], []
        for rep in range(a.reps + 1):  # the first is the untimed warm-up
            if argv[1] in ("merge", "merge-eval"):  # their outputs are not replaced without asking
                shutil.rmtree(os.path.join(work, argv[-1]), ignore_errors=True)
                if os.path.isfile(os.path.join(work, argv[-1])):
                    os.remove(os.path.join(work, argv[-1]))
            t, m = run_once(argv, work)
            if rep == 0:
                continue
            times.append(t)
            peaks.append(m)
        rows.append({"command": name, "reps": a.reps, "mean_s": statistics.mean(times),
                     "std_s": statistics.stdev(times) if len(times) > 1 else 0.0, "peak_mb": max(peaks)})
    shutil.rmtree(work)
    if a.output == "json":
        print(json.dumps(rows, indent=2))
    elif a.output == "csv":
        print("command,reps,mean_s,std_s,peak_mb")
        for r in rows:
            print(f"\"{r['command']}\",{r['reps']},{r['mean_s']:.4f},{r['std_s']:.4f},{r['peak_mb']:.1f}")
    else:
        print("| command | reps | wall time (s) | peak memory (MB) |\n|---|---|---|---|")
        for r in rows:
            print(f"| {r['command']} | {r['reps']} | {r['mean_s']:.3f} ± {r['std_s']:.3f} | {r['peak_mb']:.1f} |")


if __name__ == "__main__":
    main()
