#!/usr/bin/env bash
# How strongly should the search-value nu guide the sampler? Algorithm 1 on the same 400 tuning trials
# as run.sh (which it needs first) with the shipped nu at alpha 6 and 12 (shipped: 3) and with
# run.sh's 64-feature GAT nu at alpha 3 and 6; 6 min per evaluation on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../../.."
CDAS=${CDAS:-build/bin/cdas}
SEED=${SEED:-1}
TRIALS=${TRIALS:-400}
J=8x8_J3k4_sigma0.35
OUT=runs/search_values/sampled${TRIALS}
[ "$SEED" = 1 ] || OUT=${OUT}_seed$SEED
D64=runs/search_values/sampled/${J}_centred8_4k_sampled_t0.2_gat4x2d64_return
. experiments/search_values/alg1.sh
run() { evaluate_once "$@" --set eval.trials="$TRIALS" --set "eval.policies=[das]"; }
run alg1_shipped_alpha6 configs/eval/${J}_search_nu.yaml --set planner.alpha=6
run alg1_shipped_alpha12 configs/eval/${J}_search_nu.yaml --set planner.alpha=12
run alg1_d64_alpha3 configs/eval/${J}_search_nu.yaml --set planner.return=$D64
run alg1_d64_alpha6 configs/eval/${J}_search_nu.yaml --set planner.alpha=6 --set planner.return=$D64
echo "## $J, seed $SEED, $TRIALS trials"
"$CDAS" compare "$OUT/alg1_shipped:das" "$OUT/alg1_shipped_alpha6:das" "$OUT/alg1_shipped_alpha12:das" \
  "$OUT/alg1_centred8_4k_sampled_t0.2_gat4x2d64_alpha0:das" "$OUT/alg1_d64_alpha3:das" "$OUT/alg1_d64_alpha6:das" "$OUT/das_gain:das"
