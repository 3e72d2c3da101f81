#!/usr/bin/env bash
# How much room there is: a two-step search (eig_lookahead, policies/lookahead.h) on the first 50
# test trials (seed 0), beside greedy EIG, the one-step rollout (eig_rollout) and the shipped learned
# recipes on the same trials, paired. Two budgets: the default (8 first actions x 16 outcomes x 8
# second actions x 256 draws) and a wider one (16 x 32 x 12 x 128, three times the work); and the
# one-step rollout at 16 times its shipped budget (1024 draws, the 64 highest-EIG actions).
# Usage: experiments/ceiling/run.sh [SETTING...] (default: J3 k4 sigma 0.35 and 8x8 sigma 0.5).
# TRIALS and SEED override 50 and 0; WIDE=0 skips the wider budget, which runs after every setting's
# other runs. About 1 s (default) and 3 s (wide) per decision on one core.
set -euo pipefail
cd "$(dirname "$0")/../.."
CDAS=${CDAS:-build/bin/cdas}
SEED=${SEED:-0}
TRIALS=${TRIALS:-50}
OUT=runs/ceiling/seed${SEED}_trials$TRIALS
source scripts/algorithm1.sh
settings=("$@")
[ ${#settings[@]} -gt 0 ] || settings=(8x8_J3k4_sigma0.35 8x8_sigma0.5)
common=(--set seed="$SEED" --set eval.trials="$TRIALS" --set eval.plots=false)
run() {  # run OUT_NAME CONFIG ARGS...: evaluate once; a finished run is kept
  local name=$1 config=$2
  shift 2
  [ -f "$OUT/$name/results.json" ] || "$CDAS" evaluate -q --config "$config" "${common[@]}" --set eval.out_dir="$OUT/$name" "$@" > /dev/null
}
compare() {
  local s=$1 rows=("$OUT/$s:eig_bernoulli" "$OUT/$s:eig_rollout" "$OUT/${s}_paper_alg1:das" "$OUT/${s}_gain:das"
                   "$OUT/${s}_search_nu:das" "$OUT/${s}_large:eig_rollout" "$OUT/$s:eig_lookahead")
  [ -f "$OUT/${s}_wide/results.json" ] && rows+=("$OUT/${s}_wide:eig_lookahead")
  echo "## $s, seed $SEED, $TRIALS trials"
  "$CDAS" compare "${rows[@]}"
}
mkdir -p "$OUT"
for s in "${settings[@]}"; do
  run "$s" "configs/eval/$s.yaml" --set "eval.policies=[eig_bernoulli,eig_rollout,eig_lookahead]"
  run "${s}_paper_alg1" "configs/eval/$s.yaml" --set "eval.policies=[das]" "${DAS_ALGORITHM1[@]}"
  run "${s}_gain" "configs/eval/${s}_gain.yaml" --set "eval.policies=[das]"
  run "${s}_search_nu" "configs/eval/${s}_search_nu.yaml" --set "eval.policies=[das]"
  run "${s}_large" "configs/eval/$s.yaml" --set "eval.policies=[eig_rollout]" --set rollout.samples=1024 \
    --set rollout.candidates=64
  compare "$s"
done
[ "${WIDE:-1}" = 1 ] || exit 0
for s in "${settings[@]}"; do
  run "${s}_wide" "configs/eval/$s.yaml" --set "eval.policies=[eig_lookahead]" --set lookahead.first=16 \
    --set lookahead.outcomes=32 --set lookahead.second=12 --set rollout.samples=128
  compare "$s"
done
