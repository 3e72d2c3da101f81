#!/usr/bin/env bash
# Projects data-parallel training to N machines from measured numbers: the one-process step time at
# each per-rank batch B/N (measured here, one thread), plus a ring all-reduce of the gradients over a
# network whose bandwidth and per-message latency are arguments (defaults: 10 GbE, 50 us).
# Usage: [PARAMS=<gradient count>] scripts/project_scaling.sh [config] [global batch] [GB/s] [latency us]
set -euo pipefail
cfg=${1:-configs/train/8x8_sigma0.2_trajectory.yaml}
batch=${2:-512}
bw=${3:-1.25}
lat=${4:-50}
cdas=${CDAS:-build/bin/cdas}
out=runs/throughput/projection_b$batch
mkdir -p "$out"
ns=()
for n in 1 2 4 8 16 32 64; do
  b=$((batch / n)); [ "$b" -ge 1 ] || break
  ns+=("$n")
  "$cdas" train -q --config "$cfg" --set threads=1 --set train.batch="$b" --set train.log_every=20 \
    --set train.val_every=1000000 --set train.checkpoint_every=1000000 --stop-after 120 --overwrite \
    --set train.out="$out/n$n"
done
/usr/bin/python3 - "$out" "$batch" "$bw" "$lat" "$cfg" "${ns[@]}" <<'PY'
import json, os, sys
out, batch, bw, lat, cfg = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
ns = [int(n) for n in sys.argv[6:]]
params = int(os.environ.get("PARAMS", "190538"))   # gradients all-reduced a step (the 8x8 rho's count)
mb = params * 4 / 1e6
t1 = {}
for n in ns:
    rows = [json.loads(l) for l in open(f"{out}/n{n}/metrics.jsonl")]
    rows = [r for r in rows if r["step"] > 40]
    sps = sum(r["samples_per_s"] for r in rows) / len(rows)
    t1[n] = 1000 * (batch // n) / sps    # ms per step of one rank's share
print(f"Projection for `{cfg}`, global batch {batch}, {params:,} gradients ({mb:.2f} MB), "
      f"ring all-reduce at {bw} GB/s and {lat:.0f} us a message:\n")
print("| machines N | batch per rank | compute ms/step (measured) | all-reduce ms (model) | samples/s | speed-up | efficiency |")
print("|---|---|---|---|---|---|---|")
base = None
for n in ns:
    ar = 0.0 if n == 1 else 2 * (n - 1) / n * mb / (bw * 1e3) * 1e3 + 2 * (n - 1) * lat / 1e3
    step = t1[n] + ar
    sps = 1000 * batch / step
    base = base or sps
    print(f"| {n} | {batch // n} | {t1[n]:.1f} | {ar:.2f} | {sps:.0f} | {sps / base:.2f}× | {sps / base / n:.0%} |")
PY
