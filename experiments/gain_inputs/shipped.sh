#!/usr/bin/env bash
# The shipped configs with gain-map models (configs/eval/*_gain.yaml) against the paper's recipe on
# the same trials: D-AS as each config ships it, Algorithm 1 (nu ranks the plans, no hand-built
# term, 8 steps), eig_bernoulli and eig_rollout. SEED=0: test trials; SEED=2: fresh trials.
# Usage: experiments/gain_inputs/shipped.sh [SETTING...] (default: all four); SKIP_PAPER_DAS=1 leaves
# out the paper-recipe D-AS with the shipped ranker (the slowest run). Every run that has its
# results.json is skipped, so a killed run resumes. Times on 2 cores, per seed: J3 k4 sigma 0.35
# about 15 min, the one-agent settings 2-4 min each.
set -euo pipefail
cd "$(dirname "$0")/../.."
CDAS=${CDAS:-build/bin/cdas}
SEED=${SEED:-0}
OUT=runs/gain_inputs/shipped_seed$SEED
mkdir -p "$OUT"
alg1=(--set planner.das.steps=8 --set planner.das.return_weight=1 --set planner.das.gain_weight=0
      --set planner.das.rollout_weight=0 --set "eval.policies=[das]")
common=(--set seed="$SEED" --set eval.plots=false)
run() {  # name, then cdas evaluate options
  local name=$1; shift
  [ -f "$OUT/$name/results.json" ] || "$CDAS" evaluate -q "${common[@]}" --set eval.out_dir="$OUT/$name" "$@" > /dev/null
}
settings=("$@")
[ ${#settings[@]} -gt 0 ] || settings=(8x8_J3k4_sigma0.35 8x8_J3k4_sigma0.5 8x8_sigma0.35 8x8_sigma0.5)
for s in "${settings[@]}"; do
  [ -f configs/eval/${s}_gain.yaml ] || { echo "no configs/eval/${s}_gain.yaml"; exit 2; }
  run "${s}_gain" --config configs/eval/${s}_gain.yaml
  run "${s}_paper_alg1" --config configs/eval/$s.yaml "${alg1[@]}"
  rows=("$OUT/${s}_gain:eig_bernoulli" "$OUT/${s}_gain:eig_rollout" "$OUT/${s}_paper_alg1:das")
  w=$("$CDAS" config --config configs/eval/${s}_gain.yaml --key planner.das.return_weight)
  if awk -v w="$w" 'BEGIN { exit !(w != 1) }'; then  # the config ships another ranker than Algorithm 1's
    run "${s}_gain_alg1" --config configs/eval/${s}_gain.yaml "${alg1[@]}"
    if [ "${SKIP_PAPER_DAS:-0}" = 0 ]; then
      run "${s}_paper_das" --config configs/eval/$s.yaml --set "eval.policies=[das]"
      rows+=("$OUT/${s}_paper_das:das")
    fi
    rows+=("$OUT/${s}_gain_alg1:das")
  fi
  rows+=("$OUT/${s}_gain:das")
  echo "## $s, seed $SEED"
  "$CDAS" compare "${rows[@]}"
done
