#!/usr/bin/env bash
# The bigger-areas results of docs/bigger_areas.md: the 16x16 J = 3, k = 4, sigma = 1/16 data, its
# models (rho; nu and d with local attention, model.gat.radius 3), its test runs (seed 0, 50
# trials), the local-attention validation losses on 8x8, and the scaling table of cdas bench.
# Times on the 2-core development machine, another job sharing the cores:
#   data: 5000 episodes x 96 team steps, 259 s; rho 4000 steps about 25 min; nu, d a few minutes
#   test runs: the planners about 0.5 s a decision on one core, CAST about 1 s
set -euo pipefail
cd "$(dirname "$0")/.."
CDAS=${CDAS:-build/bin/cdas}
timed() { local label=$1; shift; local t0=$SECONDS; "$@"; echo "[bigger] $label: $((SECONDS - t0)) s"; }

s=16x16_J3k4_sigma0.0625
[ -f datasets/$s.h5 ] || timed "generate $s" "$CDAS" generate -q --config configs/data/$s.yaml
for m in trajectory return distance; do
  timed "train ${s}_$m" "$CDAS" train -q --overwrite --config configs/train/${s}_$m.yaml
done
timed "evaluate $s" "$CDAS" evaluate -q --config configs/eval/$s.yaml

# Dense against local attention on 8x8 (validation loss in each run's metrics.jsonl).
[ -f datasets/8x8_sigma0.2_20k.h5 ] || timed "generate 8x8_sigma0.2_20k" "$CDAS" generate -q --config configs/data/8x8_sigma0.2_20k.yaml
for m in return distance; do
  for r in 0 2 3 5; do
    timed "train 8x8 $m radius $r" "$CDAS" train -q --overwrite --config configs/train/8x8_sigma0.2_$m.yaml \
      --set model.gat.radius=$r --set train.out=runs/localgat/${m}_r$r
  done
done

# The scaling table: EIG and CAST, and CD-AS with untrained local-attention models where no
# trained ones exist (16x16 uses the trained ones above).
mkdir -p runs/bench
timed "bench scaling" "$CDAS" bench --tests gemm,decision --grid 8x8,16x16,32x32 --policies eig,cast,cdas \
  --steps 32,8 --gat-radius 3 --reps 3 --out runs/bench/scaling.md
