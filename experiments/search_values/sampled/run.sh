#!/usr/bin/env bash
# Does nu rank better when its training alternatives look like the sampler's proposals? J3 k4
# sigma 0.35's search-value nu (centred rollout values, 4,000 eig_rollout episodes) trained with each
# window's alternatives drawn by EIG (train.target_alternatives_from: sampled) instead of the
# highest-EIG ones, then ranking the gain-map rho's plans in Algorithm 1 on tuning trials (seed 1,
# 100), beside eig_bernoulli, the shipped rollout-ranked D-AS, the shipped search-value nu and the
# highest-EIG control (the listwise experiment's squared-error nu, evaluated here when missing).
# SEED=0 runs the evaluations on test trials. On 2 cores per nu 4-8 min of targets and 6 min of
# training, 2-3 min per evaluation.
set -euo pipefail
cd "$(dirname "$0")/../../.."
CDAS=${CDAS:-build/bin/cdas}
SEED=${SEED:-1}
E=experiments/search_values/sampled
OUT=runs/search_values/sampled
J=8x8_J3k4_sigma0.35
DATA=configs/data/${J}_eig_rollout.yaml
mkdir -p "$OUT"
JOBS=2 scripts/generate_shards.sh "$DATA" 10 --set threads=1  # skips shards and merge that exist
control=experiments/search_values/listwise/${J}_centred8_4k_mse_return
control_out=runs/search_values/listwise/${J}_centred8_4k_mse_return
[ -f "$control_out/checkpoint.pt" ] || "$CDAS" train -q --config "$control.yaml"
variants=(centred8_4k_sampled_t0.2 centred8_4k_sampled_t0.1 centred16_4k_sampled_t0.2)
for v in "${variants[@]}"; do
  c=${J}_${v}_return
  [ -f "$OUT/$c/checkpoint.pt" ] || "$CDAS" train -q --config "$E/$c.yaml"
done
. experiments/search_values/alg1.sh
rows=()
baseline_rows "$J"
evaluate_once "alg1_${J}_top_eig_seed$SEED" configs/eval/${J}_search_nu.yaml --set "eval.policies=[das]" \
  --set planner.return="$control_out"
rows+=("$OUT/alg1_${J}_top_eig_seed$SEED:das")
for v in "${variants[@]}"; do
  evaluate_once "alg1_${J}_${v}_seed$SEED" configs/eval/${J}_search_nu.yaml --set "eval.policies=[das]" \
    --set planner.return="$OUT/${J}_${v}_return"
  rows+=("$OUT/alg1_${J}_${v}_seed$SEED:das")
done
echo "## $J, seed $SEED"
"$CDAS" compare "${rows[@]}"
