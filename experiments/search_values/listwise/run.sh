#!/usr/bin/env bash
# Does a listwise loss rank better than squared error? J3 k4 sigma 0.35's search-value nu (centred
# rollout values of eight first actions per window, 4,000 eig_rollout episodes) trained with each
# loss, then ranking the gain-map rho's plans in Algorithm 1 on tuning trials (seed 1, 100), beside
# eig_bernoulli, the shipped rollout-ranked D-AS and the shipped search-value nu. SEED=0 runs the
# evaluations on test trials. The episodes (configs/data/8x8_J3k4_sigma0.35_eig_rollout.yaml) are
# generated when missing; on 2 cores about 10 min of episodes, then per nu 4 min of targets and
# 6 min of training, 2-3 min per evaluation.
set -euo pipefail
cd "$(dirname "$0")/../../.."
CDAS=${CDAS:-build/bin/cdas}
SEED=${SEED:-1}
E=experiments/search_values/listwise
OUT=runs/search_values/listwise
J=8x8_J3k4_sigma0.35
DATA=configs/data/${J}_eig_rollout.yaml
mkdir -p "$OUT"
JOBS=2 scripts/generate_shards.sh "$DATA" 10 --set threads=1  # skips shards and merge that exist
losses=(4k_mse 4k_listwise_t1 4k_listwise_t0.25 4k_listwise_t0.1 8k_listwise_t0.25)
for l in "${losses[@]}"; do
  c=${J}_centred8_${l}_return
  [ -f "$OUT/$c/checkpoint.pt" ] || "$CDAS" train -q --config "$E/$c.yaml"
done
. experiments/search_values/alg1.sh
rows=()
baseline_rows "$J"
for l in "${losses[@]}"; do
  evaluate_once "alg1_${J}_${l}_seed$SEED" configs/eval/${J}_search_nu.yaml --set "eval.policies=[das]" \
    --set planner.return="$OUT/${J}_centred8_${l}_return"
  rows+=("$OUT/alg1_${J}_${l}_seed$SEED:das")
done
echo "## $J, seed $SEED"
"$CDAS" compare "${rows[@]}"
