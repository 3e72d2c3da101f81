#!/usr/bin/env bash
# The 8x8 D-AS decision against a PyTorch-eager peer of Algorithm 1 at matched sizes, interleaved
# in one run, on this host's ISA and with AVX2 emulated (oneDNN capped by ONEDNN_MAX_CPU_ISA=AVX2,
# cdas's kernels from a build with CDAS_KERNEL_ISA=x86-64-v3).
# Usage: scripts/bench_vs_peer.sh PEER_SAMPLER.py [ROUNDS] [STEPS]   (from the repository root)
#   CDAS=build/bin/cdas-torch      the native build
#   CDAS_AVX2=build-avx2/bin/cdas-torch   a CDAS_KERNEL_ISA=x86-64-v3 build (empty: skip AVX2)
# Prints one markdown row per (ISA, steps) with the median of ROUNDS interleaved rounds.
set -euo pipefail
peer=${1:?usage: scripts/bench_vs_peer.sh PEER_SAMPLER.py [ROUNDS] [STEPS]}
rounds=${2:-3}
steps=${3:-32,8}
cdas=${CDAS:-build/bin/cdas-torch}
cdas_avx2=${CDAS_AVX2-}
out=${OUT:-runs/bench_vs_peer}
mkdir -p "$out"
: > "$out/results.jsonl"
isas=(native)
[ -n "$cdas_avx2" ] && isas+=(avx2)
for r in $(seq "$rounds"); do
  for isa in "${isas[@]}"; do
    bin=$cdas env=()
    if [ "$isa" = avx2 ]; then bin=$cdas_avx2 env=(ONEDNN_MAX_CPU_ISA=AVX2); fi
    env "${env[@]}" "$bin" bench -q --tests gemm,decision --grid 8x8 --policies das --samples 100 --steps "$steps" \
      --reps 3 -t 2 -o json > "$out/cdas_${isa}_$r.json"
    /usr/bin/python3 - "$out/cdas_${isa}_$r.json" "$isa" "$r" >> "$out/results.jsonl" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
gemm = next(r for r in j["rows"] if r["test"] == "gemm")
for row in j["rows"]:
    if row["test"] == "decision":
        steps = int(row["setting"].split("steps=")[1].split()[0])
        print(json.dumps(dict(who="cdas", isa=sys.argv[2], round=int(sys.argv[3]), steps=steps, s=row["ms_mean"] / 1e3,
                              pct_peak=row["% GEMM peak"], gemm_ms=gemm["ms_mean"], kernels=j["machine"]["cdas kernels"],
                              onednn=j["machine"]["oneDNN isa"], cpu=j["machine"]["cpu"])))
PY
    for k in ${steps//,/ }; do
      env "${env[@]}" /usr/bin/python3 "$peer" --width 32 --mult 1,2 --gat 32 --heads 2 --layers 1 --samples 100 \
        --steps "$k" --reps 3 --threads 2 | /usr/bin/python3 -c "
import json, sys; p = json.loads(sys.stdin.readlines()[-1])
print(json.dumps(dict(who='peer', isa='$isa', round=$r, steps=$k, s=p['s_per_decision'])))" >> "$out/results.jsonl"
    done
  done
done
/usr/bin/python3 - "$out/results.jsonl" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
def med(who, isa, steps, key="s"):
    v = [r[key] for r in rows if r["who"] == who and r["isa"] == isa and r["steps"] == steps]
    return statistics.median(v), len(v)
cpu = next(r["cpu"] for r in rows if r["who"] == "cdas")
print(f"host: {cpu}; medians of interleaved rounds")
print("| ISA | oneDNN | cdas kernels | GEMM 1024³ ms | steps | cdas D-AS ms | PyTorch eager ms | ratio | cdas % of GEMM peak | rounds |")
print("|---|---|---|---|---|---|---|---|---|---|")
for isa in dict.fromkeys(r["isa"] for r in rows):
    one = next(r for r in rows if r["who"] == "cdas" and r["isa"] == isa)
    for steps in sorted({r["steps"] for r in rows}, reverse=True):
        c, n = med("cdas", isa, steps); p, _ = med("peer", isa, steps)
        g, _ = med("cdas", isa, steps, "gemm_ms"); pk, _ = med("cdas", isa, steps, "pct_peak")
        print(f"| {isa} | {one['onednn']} | {one['kernels']} | {g:.1f} | {steps} | {1e3 * c:.0f} | {1e3 * p:.0f} | "
              f"{p / c:.1f}× | {pk:.0f}% | {n} |")
PY
