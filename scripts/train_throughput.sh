#!/usr/bin/env bash
# Training samples/s of one config: 1 process x 2 threads, 1 process x 1 thread, and
# 2 processes x 1 thread (data-parallel, c10d Gloo over loopback), at one global batch.
# Usage: scripts/train_throughput.sh [config] [global batch] [steps]   (run from the repository root)
# Prints a markdown table; each run's metrics.jsonl is kept under runs/throughput/.
set -euo pipefail
cfg=${1:-configs/train/8x8_sigma0.2_trajectory.yaml}
batch=${2:-128}
steps=${3:-150}
cdas=${CDAS:-build/bin/cdas}
out=runs/throughput/b$batch
port=${MASTER_PORT:-29511}
common=(--config "$cfg" --set train.batch="$batch" --set train.log_every=25 --set train.val_every=1000000
        --set train.checkpoint_every=1000000 --stop-after "$steps" --overwrite -q)
mkdir -p "$out"
"$cdas" train "${common[@]}" --set threads=2 --set train.out="$out/1x2"
"$cdas" train "${common[@]}" --set threads=1 --set train.out="$out/1x1"
# Two ranks started with torchrun's variables (torchrun itself would set the same ones).
WORLD_SIZE=2 MASTER_ADDR=127.0.0.1 MASTER_PORT=$port RANK=1 LOCAL_RANK=1 \
  "$cdas" train "${common[@]}" --set threads=1 --set train.out="$out/2x1" &
WORLD_SIZE=2 MASTER_ADDR=127.0.0.1 MASTER_PORT=$port RANK=0 LOCAL_RANK=0 \
  "$cdas" train "${common[@]}" --set threads=1 --set train.out="$out/2x1"
wait
/usr/bin/python3 - "$out" "$batch" "$steps" <<'PY'
import json, sys
out, batch, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
skip = steps // 3   # warm-up steps left out of the mean
def read(run):
    rows = [json.loads(l) for l in open(f"{out}/{run}/metrics.jsonl")]
    rows = [r for r in rows if r["step"] > skip]
    sps = sum(r["samples_per_s"] for r in rows) / len(rows)
    ar = [r["allreduce_ms_per_step"] for r in rows if "allreduce_ms_per_step" in r]
    return sps, (sum(ar) / len(ar) if ar else None)
res = {run: read(run) for run in ("1x2", "1x1", "2x1")}
best = max(res["1x2"][0], res["1x1"][0])
print(f"| processes x threads | global batch | samples/s (steps {skip + 1}-{steps}) | ms/step | all-reduce ms/step | vs best 1-process |")
print("|---|---|---|---|---|---|")
for run, (sps, ar) in res.items():
    print(f"| {run.replace('x', ' × ')} | {batch} | {sps:.0f} | {1000 * batch / sps:.1f} | "
          f"{'-' if ar is None else f'{ar:.1f}'} | {sps / best:.2f}× |")
PY
