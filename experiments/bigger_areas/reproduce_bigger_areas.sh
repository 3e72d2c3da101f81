#!/usr/bin/env bash
# The bigger-areas results of docs/experiments/bigger_areas.md: the 16x16 J = 3, k = 4 data (sigma 1/16 and 0.2), their
# models (rho; nu and d with local attention, model.gat.radius 3), their test runs (seed 0, 50
# trials), the local-attention validation losses on 8x8, and the scaling table of cdas bench.
# Times on the 2-core development machine, another job sharing the cores (about 4 h in all, most of it
# the 16x16 test runs):
#   data: 5000 episodes x 96 team steps, 259 s; rho 4000 steps about 25 min; nu, d a few minutes
#   test runs: the planners about 0.5 s a decision on one core, CAST about 1 s
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/algorithm1.sh
CDAS=${CDAS:-build/bin/cdas}
TIMED_TAG=bigger
# shellcheck source=scripts/common.sh
source scripts/common.sh

# The two 16x16 settings (sigma 0.2: data 90 s, rho 931 s; CAST about 30 min a shard of 25 trials).
for s in 16x16_J3k4_sigma0.0625 16x16_J3k4_sigma0.2; do
  [ -f datasets/$s.h5 ] || timed "generate $s" "$CDAS" generate -q --config configs/data/$s.yaml
  for m in trajectory return distance; do
    timed "train ${s}_$m" "$CDAS" train -q --overwrite --config configs/train/${s}_$m.yaml
  done
  timed "evaluate $s" "$CDAS" evaluate -q --config configs/eval/$s.yaml
done
# The guidance scale on 16x16 tuning trials (seed 1, 20 trials), D-AS ranking by nu (Algorithm 1).
for a in 3 0; do
  timed "16x16 alpha $a" "$CDAS" evaluate -q --config configs/eval/16x16_J3k4_sigma0.0625.yaml --set seed=1 \
    --set eval.trials=20 --set planner.alpha=$a --set planner.das.return_weight=1 --set planner.das.gain_weight=0 \
    --set 'eval.policies=[eig, eig_bernoulli, das]' --set eval.out_dir=runs/alpha16/a$a
done
# What D-AS ranks its plans by on 16x16 tuning trials (seed 1, 20): nu (Algorithm 1) against the
# plan's information gain, which the configs ship (about 25 min a run at sigma 0.2 on 2 cores).
for s in 16x16_J3k4_sigma0.0625 16x16_J3k4_sigma0.2; do
  for rank in "1 0" "0 1"; do
    read -r rw gw <<< "$rank"
    timed "16x16 ranking $s return $rw gain $gw" "$CDAS" evaluate -q --config configs/eval/$s.yaml --set seed=1 \
      --set eval.trials=20 --set planner.das.return_weight=$rw --set planner.das.gain_weight=$gw \
      --set 'eval.policies=[eig, eig_bernoulli, das]' --set eval.out_dir=runs/rank16/${s}_return${rw}_gain$gw
  done
done

# Few sampling steps: tuning trials (seed 1) and test trials (seed 0), 100 each, paired by cdas compare.
few() {  # NAME SETTING SEED POLICIES STEPS [SAMPLER]
  timed "few steps $1" "$CDAS" evaluate -q --config configs/eval/$2.yaml --set seed=$3 --set eval.trials=100 \
    --set eval.stop_at_recovery=true --set "eval.policies=$4" --set planner.steps=$5 \
    --set planner.sampler=${6:-ancestral} --set eval.out_dir=runs/fewsteps/$1 \
    "${DAS_ALGORITHM1[@]}" --set planner.cdas.steps=0  # Algorithm 1 at planner.steps for both, as the study ran
}
for st in 32 8 4; do few cdas_tune_s$st 8x8_sigma0.0625 1 '[eig, cdas]' $st; done
for st in 8 4; do few cdas_tune_ddim$st 8x8_sigma0.0625 1 '[eig, cdas]' $st ddim; done
for st in 32 8; do
  few das02_tune_s$st 8x8_sigma0.2 1 '[eig, das]' $st
  few test_8x8_sigma0.0625_s$st 8x8_sigma0.0625 0 '[eig, das, cdas]' $st
  few test_8x8_sigma0.2_s$st 8x8_sigma0.2 0 '[eig, das, cdas]' $st
  few test_8x8_J3k4_sigma0.0625_s$st 8x8_J3k4_sigma0.0625 0 '[eig, das, cdas]' $st
done
for p in das cdas; do
  for s in 8x8_sigma0.0625 8x8_sigma0.2 8x8_J3k4_sigma0.0625; do
    "$CDAS" compare runs/fewsteps/test_${s}_s32:$p runs/fewsteps/test_${s}_s8:$p
  done
done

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
