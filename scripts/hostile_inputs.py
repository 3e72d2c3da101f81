#!/usr/bin/python3
"""Hostile inputs against every cdas subcommand, with the outcome each must have.

Bad configs and --set values, bad flags, damaged and crafted episode files, checkpoints and
results, FIFOs, devices and folders where a file is read, other people's files and folders where
an output goes, and a disk that fills up. Each case expects one outcome:

  refused   exit 2, with the named file, key or value in the message
  io-error  exit 1, with the named path and the reason
  ran       exit 0

and, whatever it expects, must not crash (a signal, "terminate called", a C++ stack trace), hang
(over --timeout seconds) or change a file it was not asked to replace ("lost"). Prints the counts
by outcome and each case whose outcome differs; exits 1 when any does.

    /usr/bin/python3 scripts/hostile_inputs.py [--cdas build/bin/cdas] [-o md|json] [-k FILTER]
"""
import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CRASH_MARKS = ("terminate called", "Segmentation fault", "frame #0", "Aborted", "core dumped",
               "AddressSanitizer", "runtime error:")

try:
    import h5py  # Debian's python3-h5py, for crafted episode files
except ImportError:  # the h5py cases are skipped, and counted as such
    h5py = None


def digest(path):
    if os.path.isdir(path):
        h = hashlib.sha256()
        for base, dirs, files in sorted(os.walk(path)):
            dirs.sort()
            for f in sorted(files):
                p = os.path.join(base, f)
                h.update(os.path.relpath(p, path).encode())
                h.update(digest(p).encode())
        return "dir:" + h.hexdigest()
    if not os.path.lexists(path):
        return "missing"
    if not os.path.isfile(path):
        return "special:" + str(os.stat(path).st_mode)
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


class Work:
    """The inputs every case starts from, made once in a temporary folder."""

    def __init__(self, cdas):
        self.cdas = cdas
        self.dir = tempfile.mkdtemp(prefix="cdas_hostile_")
        small = ["--set", "data.episodes=8", "--set", "data.steps=8", "--set", "threads=1"]
        self.run([cdas, "generate", "-q", *small, "-o", "e.h5"])
        self.run([cdas, "generate", "-q", *small, "--shard", "0/2", "-o", "s0.h5"])
        self.run([cdas, "generate", "-q", *small, "--shard", "1/2", "-o", "s1.h5"])
        ev = [cdas, "evaluate", "-q", "--set", "eval.trials=4", "--set", "eval.max_measurements=4",
              "--set", "eval.policies=[eig,random]", "--set", "eval.plots=false", "--set", "eval.out_dir=ev"]
        self.run(ev + ["--shard", "0/2"])
        self.run(ev + ["--shard", "1/2"])
        self.write("notes.txt", b"the user's notes\n")
        os.makedirs(self.path("user"))
        self.write("user/mine.txt", b"the user's file\n")
        self.write("garbage.bin", os.urandom(4096))
        self.write("empty", b"")
        with open(self.path("e.h5"), "rb") as f:
            self.write("half.h5", f.read()[: os.path.getsize(self.path("e.h5")) // 2])
        os.mkfifo(self.path("fifo"))
        self.checkpoint = os.path.join(ROOT, "checkpoints", "1x16_sigma0.0625_return")
        with open(os.path.join(self.checkpoint, "checkpoint.pt"), "rb") as f:
            good = f.read()
        self.write("truncated.pt", good[: len(good) // 3])
        flipped = bytearray(good)
        flipped[len(flipped) // 2] ^= 0xFF
        self.write("flipped.pt", bytes(flipped))
        self.write("bad.yaml", b"grid: {rows: 8, colls: 8}\n")
        self.write("two_docs.yaml", b"seed: 1\n...\nseed: 2\n")
        self.write("not_yaml.yaml", b"grid: {rows: [8\n")
        self.write("results_garbage/results.json", b"{not json")
        self.write("results_garbage/config.yaml", b"seed: 0\n")

    def path(self, rel):
        return os.path.join(self.dir, rel)

    def write(self, rel, data):
        os.makedirs(os.path.dirname(self.path(rel)), exist_ok=True)
        with open(self.path(rel), "wb") as f:
            f.write(data)

    def run(self, argv):
        subprocess.run(argv, cwd=self.dir, check=True, stdout=subprocess.DEVNULL)

    def h5_copy(self, name, edit):
        """A copy of e.h5 edited with h5py."""
        shutil.copy(self.path("e.h5"), self.path(name))
        with h5py.File(self.path(name), "r+") as f:
            edit(f)


def cases(w):
    """(name, argv after cdas, expected outcome, text the message must hold, protected paths, full disk KB)."""
    ev = ["evaluate", "-q", "--set", "eval.trials=2", "--set", "eval.max_measurements=3", "--set",
          "eval.policies=[eig]", "--set", "eval.plots=false"]
    gen = ["generate", "-q", "--set", "data.episodes=4", "--set", "data.steps=4", "--set", "threads=1"]
    train = ["train", "-q", "--set", "train.steps=2", "--set", "threads=1"]
    user = ["notes.txt", "user"]
    out = []

    def case(name, argv, expect, says="", protect=(), disk_kb=None):
        out.append((name, argv, expect, says, list(protect) + user, disk_kb))

    # Configs and --set, through the commands that read them.
    for cmd in (["config"], ev, gen, train, ["bench", "--tests", "gemm", "--reps", "1"]):
        head = cmd[0]
        case(f"{head}: unknown key", cmd + ["--set", "grid.colls=8"], "refused", "grid.colls")
        case(f"{head}: wrong type", cmd + ["--set", "grid.rows=eight"], "refused", "grid.rows")
        case(f"{head}: out of range", cmd + ["--set", "sensing.sigma=-1"], "refused", "sensing.sigma")
        case(f"{head}: config file with a typo", cmd + ["--config", "bad.yaml"], "refused", "grid.colls")
        case(f"{head}: config is a FIFO", cmd + ["--config", "fifo"], "refused", "fifo")
        case(f"{head}: config is a folder", cmd + ["--config", "user"], "refused", "user")
        case(f"{head}: config after '...'", cmd + ["--config", "two_docs.yaml"], "refused", "2 YAML documents")
    for key, value in [("grid.rows", "0"), ("grid.rows", "100000"), ("grid.cols", "-3"), ("targets.k", "1000"),
                       ("sensing.sigma", "0"), ("sensing.sigma", ".nan"), ("sensing.fov_depth", "0"),
                       ("threads", "100000"), ("threads", "4096"), ("seed", "-1"), ("eval.trials", "0"),
                       ("eval.max_measurements", "0"), ("eval.policies", "[]"), ("eval.policies", "[nope]"),
                       ("eval.reference", "nope"), ("team.agents", "0"), ("team.p_drop", "1.5"),
                       ("cost.speed_mps", "0"), ("limits.max_memory_mb", "1"), ("recovery.rule", "majority"),
                       ("train.beta2", "1.0"), ("train.lr", "-1"), ("train.batch", "0"),
                       ("planner.samples", "0"), ("cast.rollouts", "0"), ("device", "tpu")]:
        case(f"evaluate: {key}={value}", ev + ["--set", f"{key}={value}"], "refused", key.split(".")[-1])
    case("config: --set value holding a second document", ["config", "--set", "seed=1\n---\n2"], "refused",
         "2 YAML documents")
    case("config: --set without '='", ["config", "--set", "seed"], "refused", "key=value")
    case("config: not YAML", ["config", "--config", "not_yaml.yaml"], "refused", "not valid YAML")
    case("config: --key unknown", ["config", "--key", "grid.nope"], "refused", "grid.nope")
    case("config: --describe unknown section", ["config", "--describe", "nope"], "refused", "nope")

    # Flags.
    for sub in (ev, gen):
        for shard in ("", "2/2", "1/0", "a/b", "+1/2", "-1/2"):
            case(f"{sub[0]}: --shard '{shard}'", sub + ["--shard", shard], "refused", "shard")
    case("train: --stop-after 0", train + ["--set", "train.data=e.h5", "--set", "train.out=r0", "--stop-after", "0"],
         "refused", "stop-after")
    case("train: --stop-after -5", train + ["--set", "train.data=e.h5", "--set", "train.out=r0", "--stop-after", "-5"],
         "refused", "stop-after")
    case("train: --resume without a checkpoint", train + ["--set", "train.data=e.h5", "--set", "train.out=r1",
                                                          "--resume"], "refused", "--resume")
    case("bench: --reps 0", ["bench", "--reps", "0"], "refused", "reps")
    case("bench: bad --grid", ["bench", "--tests", "decision", "--grid", "8y8"], "refused", "8y8")
    case("compare: one run only", ["compare", "ev/shard0of2:eig"], "refused", "")
    case("no subcommand", [], "refused", "")
    case("unknown subcommand", ["frobnicate"], "refused", "subcommand")
    case("unknown flag", ev + ["--no-such-flag"], "refused", "no-such-flag")

    # Episode files read by train, select and merge.
    bad_episodes = [("garbage", "garbage.bin", "garbage.bin"), ("empty", "empty", "empty"),
                    ("truncated", "half.h5", "half.h5"), ("FIFO", "fifo", "is a FIFO"),
                    ("folder", "user", "is a folder"), ("device", "/dev/zero", "/dev/zero"),
                    ("missing", "nothing.h5", "nothing.h5"), ("a results file", "ev/shard0of2/results.json",
                                                             "results.json")]
    if h5py is not None:
        import numpy as np
        w.h5_copy("attr_array.h5", lambda f: (f.attrs.__delitem__("grid_rows"),
                                              f.attrs.create("grid_rows", np.full(1000, 16, dtype=np.int64))))
        w.h5_copy("attr_string_array.h5", lambda f: (f.attrs.__delitem__("config"),
                                                     f.attrs.create("config", ["a", "b", "c"])))

        def float_actions(f):
            a = f["action"][...].astype(np.float64) + 0.5
            del f["action"]
            f.create_dataset("action", data=a)

        def nan_time(f):
            t = f["time_s"][...]
            t.flat[0] = np.nan
            f["time_s"][...] = t

        def int_reward(f):
            r = f["reward"][...].astype(np.int32)
            del f["reward"]
            f.create_dataset("reward", data=r)

        w.h5_copy("float_actions.h5", float_actions)
        w.h5_copy("nan_time.h5", nan_time)
        w.h5_copy("int_reward.h5", int_reward)
        bad_episodes += [("attribute array", "attr_array.h5", "grid_rows"),
                         ("string attribute array", "attr_string_array.h5", "config"),
                         ("fractional actions", "float_actions.h5", "action"),
                         ("NaN time", "nan_time.h5", "time_s"), ("integer rewards", "int_reward.h5", "reward")]
    for i, (what, path, says) in enumerate(bad_episodes):
        cli11 = what == "folder"  # CLI11's own check of the file arguments
        case(f"train.data: {what}", train + ["--set", f"train.data={path}", "--set", f"train.out=rt{i}"], "refused", says)
        case(f"select: {what}", ["select", path, "--recovered-within", "4", "-o", f"sel{i}.h5"], "refused",
             "directory" if cli11 else says)
        case(f"merge: {what}", ["merge", path, "-o", f"m{i}.h5"], "refused", "directory" if cli11 else says)
    case("merge: shards of two settings", ["merge", "s0.h5", "e.h5", "-o", "m.h5"], "refused", "e.h5")

    # Checkpoints, read by export, evaluate (a planner) and train --init.
    bad_checkpoints = [("garbage", "garbage.bin"), ("truncated", "truncated.pt"), ("flipped byte", "flipped.pt"),
                       ("FIFO", "fifo"), ("folder without a checkpoint", "user"), ("empty", "empty"),
                       ("an episode file", "e.h5"), ("device", "/dev/zero")]
    ck = os.path.join(ROOT, "checkpoints")
    planner = ["--set", "eval.policies=[das]", "--set", f"planner.trajectory={ck}/1x16_sigma0.0625_trajectory",
               "--set", f"planner.distance={ck}/1x16_sigma0.0625_distance"]
    for i, (what, path) in enumerate(bad_checkpoints):
        case(f"export: {what}", ["export", "--checkpoint", path, "-o", f"bundle{i}"], "refused", path)
        case(f"planner.return: {what}", ev + planner + ["--set", f"planner.return={path}",
                                                        "--set", f"eval.out_dir=ev_das{i}"], "refused", path)

    # Results read by merge-eval and compare.
    case("merge-eval: garbage results.json", ["merge-eval", "results_garbage", "ev/shard1of2", "-o", "mr"], "refused",
         "results_garbage")
    case("merge-eval: a folder without results", ["merge-eval", "user", "ev/shard1of2", "-o", "mr"], "refused", "user")
    case("merge-eval: a shard twice", ["merge-eval", "ev/shard0of2", "ev/shard0of2", "-o", "mr"], "refused", "twice")
    case("merge-eval: a shard missing", ["merge-eval", "ev/shard0of2", "-o", "mr"], "refused", "trials")
    case("compare: no such policy", ["compare", "ev/shard0of2:eig", "ev/shard0of2:ts"], "refused", "ts")
    case("compare: garbage", ["compare", "results_garbage:eig", "ev/shard0of2:eig"], "refused", "results_garbage")

    # Outputs over what cdas did not write, its own inputs and devices.
    case("generate -o a user's file", gen + ["-o", "notes.txt"], "refused", "notes.txt")
    case("generate -o a folder", gen + ["-o", "user"], "refused", "user")
    case("generate -o a device", gen + ["-o", "/dev/null"], "refused", "/dev/null")
    case("generate -o its own earlier file", gen + ["-o", "e2.h5"], "ran")
    case("merge -o one of its inputs", ["merge", "s0.h5", "s1.h5", "-o", "s0.h5"], "refused", "s0.h5", ["s0.h5"])
    case("merge -o a user's file", ["merge", "s0.h5", "s1.h5", "-o", "notes.txt"], "refused", "notes.txt")
    case("select -o its input", ["select", "e.h5", "--recovered-within", "4", "-o", "e.h5"], "refused", "e.h5", ["e.h5"])
    case("select -o a user's file", ["select", "e.h5", "--recovered-within", "4", "-o", "notes.txt"], "refused",
         "notes.txt")
    case("evaluate into a user's folder", ev + ["--set", "eval.out_dir=user"], "refused", "user")
    case("evaluate into a file", ev + ["--set", "eval.out_dir=notes.txt"], "refused", "notes.txt")
    case("evaluate --trace over a user's file", ev + ["--set", "eval.out_dir=ev_t", "--trace", "notes.txt"],
         "refused", "notes.txt")
    case("merge-eval -o one of its shards", ["merge-eval", "ev/shard0of2", "ev/shard1of2", "-o", "ev/shard0of2"],
         "refused", "shard0of2", ["ev"])
    case("merge-eval -o a user's folder", ["merge-eval", "ev/shard0of2", "ev/shard1of2", "-o", "user"], "refused",
         "user")
    case("train into a user's folder", train + ["--set", "train.data=e.h5", "--set", "train.out=user"], "refused",
         "user")
    case("train.out is a file", train + ["--set", "train.data=e.h5", "--set", "train.out=notes.txt"], "refused",
         "notes.txt")
    case("export -o a file", ["export", "--checkpoint", w.checkpoint, "-o", "notes.txt"], "refused", "notes.txt")
    case("export -o a user's folder", ["export", "--checkpoint", w.checkpoint, "-o", "user"], "refused", "user")
    case("config > /dev/full", ["config", ">/dev/full"], "io-error", "standard output")

    # Work too large for the memory budget, refused before it starts.
    case("evaluate: cast.rollouts 1e8", ev + ["--set", "eval.policies=[cast]", "--set", "cast.rollouts=100000000"],
         "refused", "cast.rollouts")
    case("evaluate: 1024x1024 grid, fov_depth 64", ev + ["--set", "grid.rows=1024", "--set", "grid.cols=1024",
                                                         "--set", "sensing.fov_depth=64"], "refused", "fov_depth")
    case("explain coverage-bound: 1024x1024 grid, fov_depth 64",
         ["explain", "coverage-bound", "--set", "grid.rows=1024", "--set", "grid.cols=1024", "--set",
          "sensing.fov_depth=64"], "refused", "fov_depth")
    case("evaluate --trace of 64x64 x 100 trials", ev + ["--set", "grid.rows=64", "--set", "grid.cols=64", "--set",
                                                         "eval.trials=100", "--set", "eval.max_measurements=150",
                                                         "--set", "limits.max_memory_mb=1024", "--trace", "big.jsonl"],
         "refused", "--trace")
    case("train: batch 1e6 under 256 MB", train + ["--set", "train.data=e.h5", "--set", "train.out=rb", "--set",
                                                    "train.batch=1000000", "--set", "limits.max_memory_mb=256"],
         "refused", "train.batch")

    # A disk that fills up (tests/support/full_disk.sh): exit 1, the earlier file as it was.
    case("generate on a full disk", gen + ["--set", "data.episodes=400", "--set", "data.steps=20", "-o", "e.h5"],
         "io-error", "e.h5", ["e.h5"], disk_kb=40)
    case("merge on a full disk", ["merge", "s0.h5", "s1.h5", "-o", "e.h5"], "io-error", "e.h5", ["e.h5"], disk_kb=4)
    case("select on a full disk", ["select", "s0.h5", "--recovered-within", "8", "--append", "s1.h5", "--overwrite",
                                   "-o", "e.h5"], "io-error", "e.h5", ["e.h5"], disk_kb=4)
    case("evaluate on a full disk", ["evaluate", "-q", "--set", "eval.trials=400", "--set", "eval.plots=false",
                                     "--set", "eval.policies=[eig,random]", "--set", "eval.out_dir=ev/shard0of2"],
         "io-error", "shard0of2", ["ev/shard0of2"], disk_kb=4)
    return out


# Cases whose outcome is known to fall short, reported apart and not failed on (docs/hardening.md).
# A case named here with its reason: none at present.
KNOWN_GAPS = {}


def needs_torch(argv):
    return bool(argv) and (argv[0] in ("train", "export", "bench", "explain") or "eval.policies=[das]" in argv)


def classify(rc, text, timed_out, changed):
    if timed_out:
        return "hang"
    if rc < 0 or rc >= 128 or any(m in text for m in CRASH_MARKS):
        return "crash"
    if changed:
        return "lost"
    return {0: "ran", 1: "io-error", 2: "refused"}.get(rc, f"exit {rc}")


def run_case(w, case, timeout):
    name, argv, expect, says, protect, disk_kb = case
    before = {p: digest(w.path(p)) for p in protect}
    redirect_full = argv and argv[-1] == ">/dev/full"
    if redirect_full:
        argv = argv[:-1]
    cmd = [w.cdas, *argv]
    if disk_kb is not None:
        cmd = [os.path.join(ROOT, "tests", "support", "full_disk.sh"), str(disk_kb), w.dir, *cmd]
    start = time.perf_counter()
    try:
        stdout = open("/dev/full", "w") if redirect_full else subprocess.PIPE
        p = subprocess.run(cmd, cwd=w.dir, stdout=stdout, stderr=subprocess.PIPE, timeout=timeout)
        text = (p.stdout.decode(errors="replace") if p.stdout else "") + p.stderr.decode(errors="replace")
        rc, timed_out = p.returncode, False
    except subprocess.TimeoutExpired as e:
        text, rc, timed_out = (e.stderr or b"").decode(errors="replace"), None, True
    seconds = time.perf_counter() - start
    changed = [p for p in protect if digest(w.path(p)) != before[p]]
    outcome = classify(rc, text, timed_out, changed)
    ok = outcome == expect and (not says or says in text)
    return {"case": name, "known_gap": KNOWN_GAPS.get(name, "") if not ok else "", "expected": expect, "outcome": outcome, "ok": ok, "seconds": round(seconds, 3),
            "message": text.strip().splitlines()[-1][:300] if text.strip() else "", "changed": changed}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cdas", default=os.path.join(ROOT, "build", "bin", "cdas"))
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("-o", "--output", choices=["md", "json"], default="md")
    ap.add_argument("-k", "--filter", default="", help="run only the cases whose name holds this text")
    ap.add_argument("--skip-torch", action="store_true",
                    help="leave out the cases that cdas-torch runs (train, export, bench, explain, learned policies): "
                         "the short form for the sanitizer builds, where each start of LibTorch takes seconds")
    a = ap.parse_args()
    w = Work(os.path.abspath(a.cdas))
    results = []
    try:
        for c in cases(w):
            if a.filter in c[0] and not (a.skip_torch and needs_torch(c[1])):
                results.append(run_case(w, c, a.timeout))
    finally:
        shutil.rmtree(w.dir, ignore_errors=True)
    counts = {}
    for r in results:
        counts[r["outcome"]] = counts.get(r["outcome"], 0) + 1
    known = [r for r in results if not r["ok"] and r["known_gap"]]
    failed = [r for r in results if not r["ok"] and not r["known_gap"]]
    if a.output == "json":
        print(json.dumps({"cases": len(results), "counts": counts, "failed": failed, "known_gaps": known,
                          "results": results}, indent=1))
    else:
        print(f"{len(results)} cases{'' if h5py else ' (h5py missing: crafted episode files skipped)'}; "
              f"{len(results) - len(failed) - len(known)} as expected, {len(known)} known gaps, {len(failed)} not\n")
        print("| outcome | cases |\n|---|---|")
        for k in sorted(counts):
            print(f"| {k} | {counts[k]} |")
        for r in known:
            print(f"\nknown gap: {r['case']} ({r['outcome']}): {r['known_gap']}")
        if failed:
            print("\n| case | expected | outcome | message |\n|---|---|---|---|")
            for r in failed:
                print(f"| {r['case']} | {r['expected']} | {r['outcome']} | {r['message'].replace('|', '/')} |")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
