#!/usr/bin/env bash
# Does nu rank better when its training alternatives look like the sampler's proposals? J3 k4
# sigma 0.35's search-value nu (centred rollout values, 4,000 eig_rollout episodes) trained with each
# window's alternatives drawn by EIG (train.target_alternatives_from: sampled) instead of the
# highest-EIG ones (the control: the listwise experiment's squared-error nu), and with a larger GAT;
# each ranks the gain-map rho's plans in Algorithm 1, unguided (alpha 0: nu only ranks), on 400 tuning
# trials (seed 1), beside eig_bernoulli, the shipped rollout-ranked D-AS and the shipped search-value
# Algorithm 1 guided and unguided. SEED=0 runs the evaluations on test trials, TRIALS another count.
# On 2 cores per nu 4-8 min of targets and 6-12 min of training; 2 min per unguided evaluation,
# 6 min guided, 12 min for D-AS.
set -euo pipefail
cd "$(dirname "$0")/../../.."
CDAS=${CDAS:-build/bin/cdas}
SEED=${SEED:-1}
TRIALS=${TRIALS:-400}
E=experiments/search_values/sampled
J=8x8_J3k4_sigma0.35
NU=runs/search_values/sampled
OUT=runs/search_values/sampled${TRIALS}
[ "$SEED" = 1 ] || OUT=${OUT}_seed$SEED
DATA=configs/data/${J}_eig_rollout.yaml
mkdir -p "$OUT"
JOBS=2 scripts/generate_shards.sh "$DATA" 10 --set threads=1  # skips shards and merge that exist
control=experiments/search_values/listwise/${J}_centred8_4k_mse_return
control_out=runs/search_values/listwise/${J}_centred8_4k_mse_return
[ -f "$control_out/checkpoint.pt" ] || "$CDAS" train -q --config "$control.yaml"
variants=(centred8_4k_sampled_t0.2 centred8_4k_sampled_t0.1 centred16_4k_sampled_t0.2
          centred8_4k_sampled_t0.2_gat4x2d32 centred8_4k_sampled_t0.2_gat4x2d64)
for v in "${variants[@]}"; do
  c=${J}_${v}_return
  [ -f "$NU/$c/checkpoint.pt" ] || "$CDAS" train -q --config "$E/$c.yaml"
done
. experiments/search_values/alg1.sh
run() { evaluate_once "$@" --set eval.trials="$TRIALS"; }
run das_gain configs/eval/${J}_gain.yaml --set "eval.policies=[das]"
run alg1_shipped configs/eval/${J}_search_nu.yaml --set "eval.policies=[das]"
run alg1_shipped_alpha0 configs/eval/${J}_search_nu.yaml --set "eval.policies=[das,eig_bernoulli]" --set planner.alpha=0
run alg1_top_eig_alpha0 configs/eval/${J}_search_nu.yaml --set "eval.policies=[das]" --set planner.alpha=0 \
  --set planner.return="$control_out"
rows=("$OUT/alg1_shipped_alpha0:eig_bernoulli" "$OUT/das_gain:das" "$OUT/alg1_shipped:das" "$OUT/alg1_shipped_alpha0:das"
      "$OUT/alg1_top_eig_alpha0:das")
for v in "${variants[@]}"; do
  run "alg1_${v}_alpha0" configs/eval/${J}_search_nu.yaml --set "eval.policies=[das]" --set planner.alpha=0 \
    --set planner.return="$NU/${J}_${v}_return"
  rows+=("$OUT/alg1_${v}_alpha0:das")
done
echo "## $J, seed $SEED, $TRIALS trials"
"$CDAS" compare "${rows[@]}"
