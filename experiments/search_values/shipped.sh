#!/usr/bin/env bash
# The shipped configs/eval/*_search_nu.yaml (Algorithm 1 ranked by the search-value nu) on the
# trials of the gain-map recipe's runs, against eig_bernoulli, eig_rollout, the gain-map Algorithm 1
# (its nu regressed on the teacher's return) and the shipped D-AS, paired. SEED=0: test trials;
# SEED=2: fresh trials. Usage: experiments/search_values/shipped.sh [SETTING...] (default: all four;
# J3 k4 sigma 0.5 has test trials only). The runs it compares with come from
# experiments/gain_inputs/shipped.sh, started here when missing. Times on 2 cores, per seed: 2-4 min
# per one-agent setting, 5-8 min per team setting (more when the gain-map runs are missing).
set -euo pipefail
cd "$(dirname "$0")/../.."
CDAS=${CDAS:-build/bin/cdas}
SEED=${SEED:-0}
OUT=runs/search_values/test_seed$SEED
G=runs/gain_inputs/shipped_seed$SEED
mkdir -p "$OUT"
settings=("$@")
[ ${#settings[@]} -gt 0 ] || settings=(8x8_J3k4_sigma0.35 8x8_J3k4_sigma0.5 8x8_sigma0.35 8x8_sigma0.5)
for s in "${settings[@]}"; do
  [ -f "$G/${s}_gain/results.json" ] || SKIP_PAPER_DAS=1 SEED="$SEED" experiments/gain_inputs/shipped.sh "$s" > /dev/null
  [ -f "$OUT/alg1_$s/results.json" ] || "$CDAS" evaluate -q --config "configs/eval/${s}_search_nu.yaml" --set seed="$SEED" \
    --set eval.plots=false --set eval.out_dir="$OUT/alg1_$s" --set "eval.policies=[das]" > /dev/null
  rows=("$G/${s}_gain:eig_bernoulli" "$G/${s}_gain:eig_rollout")
  [ -d "$G/${s}_gain_alg1" ] && rows+=("$G/${s}_gain_alg1:das")
  rows+=("$G/${s}_gain:das" "$OUT/alg1_$s:das")
  echo "## $s, seed $SEED"
  "$CDAS" compare "${rows[@]}"
done
