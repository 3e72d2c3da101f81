#!/usr/bin/env bash
# Are the search-value targets too noisy? J3 k4 sigma 0.35's nu (centred rollout values of eight first
# actions per window, 4,000 episodes) with 64 and with 256 belief draws per target, each ranking the
# gain-map rho's plans in Algorithm 1 on tuning trials (seed 1, 100), paired with the shipped D-AS
# and eig_bernoulli of experiments/search_values/run.sh (run here when missing). SEED=0 / 2 runs the
# same on test / fresh trials. Times on 2 cores: 4 min (64 draws) and 15 min (256) of targets, 6 min
# of training each, 2-3 min per evaluation.
set -euo pipefail
cd "$(dirname "$0")/../../.."
CDAS=${CDAS:-build/bin/cdas}
SEED=${SEED:-1}
E=experiments/search_values/draws
OUT=runs/search_values/draws
J=8x8_J3k4_sigma0.35
mkdir -p "$OUT"
for d in 64 256; do
  c=${J}_centred8_4k_draws${d}_return
  [ -f "$OUT/$c/checkpoint.pt" ] || "$CDAS" train -q --config "$E/$c.yaml"
done
. experiments/search_values/alg1.sh
rows=()
baseline_rows "$J"
for d in 64 256; do
  evaluate_once "alg1_${J}_draws${d}_seed$SEED" configs/eval/${J}_search_nu.yaml --set "eval.policies=[das]" \
    --set planner.return="$OUT/${J}_centred8_4k_draws${d}_return"
  rows+=("$OUT/alg1_${J}_draws${d}_seed$SEED:das")
done
echo "## $J, seed $SEED"
"$CDAS" compare "${rows[@]}"
