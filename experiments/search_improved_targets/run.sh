#!/usr/bin/env bash
# Search-improved targets in J3 k4 sigma 0.35: episodes of eig_rollout (the search-improved teacher),
# rho and nu trained on them, and Algorithm 1 (nu ranks the plans, no hand-built term) on tuning
# trials (seed 1, 50) against the shipped models, rho alone (N = 1, alpha = 0), eig_bernoulli and
# eig_rollout. Every step skips what is already there, so a killed run resumes.
# Times on 2 shared cores: data 36 min (one thread, 10 shards), rho 7 min, nu 1 min, evaluations ~15 min.
set -euo pipefail
cd "$(dirname "$0")/../.."
CDAS=${CDAS:-build/bin/cdas}
E=experiments/search_improved_targets/configs
OUT=runs/lookahead
mkdir -p "$OUT"
scripts/generate_shards.sh configs/data/8x8_J3k4_sigma0.35_eig_rollout.yaml 10 --set threads=1
for m in trajectory return; do
  [ -f "$OUT/8x8_J3k4_sigma0.35_eig_rollout_$m/checkpoint.pt" ] ||
    "$CDAS" train -q --config $E/8x8_J3k4_sigma0.35_eig_rollout_$m.yaml
done
EVAL=$E/8x8_J3k4_sigma0.35_eig_rollout_eval.yaml
shipped=(--set planner.trajectory=checkpoints/8x8_J3k4_sigma0.35_trajectory --set planner.return=checkpoints/8x8_J3k4_sigma0.35_return)
alone=(--set planner.samples=1 --set planner.alpha=0)
run() {  # name, then cdas evaluate options
  local name=$1; shift
  [ -f "$OUT/$name/results.json" ] || "$CDAS" evaluate -q --config $EVAL --set eval.out_dir="$OUT/$name" --set eval.plots=false "$@"
}
run new_models
run shipped_models "${shipped[@]}" --set "eval.policies=[das,eig_bernoulli]"
run new_rho_alone "${alone[@]}" --set "eval.policies=[das,eig_bernoulli]"
run shipped_rho_alone "${alone[@]}" "${shipped[@]}" --set "eval.policies=[das,eig_bernoulli]"
run teacher --set rollout.samples=64 --set "eval.policies=[eig_rollout,eig_bernoulli]"
"$CDAS" compare "$OUT/new_models:eig_bernoulli" "$OUT/new_models:das" "$OUT/shipped_models:das" \
  "$OUT/new_rho_alone:das" "$OUT/shipped_rho_alone:das" "$OUT/new_models:eig_rollout" "$OUT/teacher:eig_rollout"
