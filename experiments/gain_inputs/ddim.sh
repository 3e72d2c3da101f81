#!/usr/bin/env bash
# rho alone (N = 1, alpha = 0: one unguided plan, its first action executed) with the deterministic
# DDIM sampler (planner.sampler ddim, eta 0: no noise after the initial draw) against the ancestral
# sampler it ships with, in 8x8 sigma 0.35 and 0.5, the gain-map rho of the _gain configs, beside the
# teacher (eig_bernoulli), on tuning trials (seed 1, 100). SEED=0 runs the test trials. About a
# minute per run on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
CDAS=${CDAS:-build/bin/cdas}
SEED=${SEED:-1}
OUT=runs/gain_inputs/ddim
mkdir -p "$OUT"
run() {  # name, config, then cdas evaluate options
  local name=$1 config=$2; shift 2
  [ -f "$OUT/$name/results.json" ] ||
    "$CDAS" evaluate -q --config "$config" --set seed="$SEED" --set eval.plots=false --set eval.out_dir="$OUT/$name" "$@" > /dev/null
}
alone=(--set planner.samples=1 --set planner.alpha=0 --set planner.das.rollout_weight=0 --set planner.das.gain_weight=0
       --set "eval.policies=[das]")
for s in 8x8_sigma0.35 8x8_sigma0.5; do
  C=configs/eval/${s}_gain.yaml
  run "${s}_eig_bernoulli_seed$SEED" $C --set "eval.policies=[eig_bernoulli]"
  run "${s}_alone_ancestral_seed$SEED" $C "${alone[@]}"
  for k in 8 32; do
    run "${s}_alone_ddim${k}_seed$SEED" $C "${alone[@]}" --set planner.das.sampler=ddim --set planner.das.eta=0 \
      --set planner.das.steps=$k
  done
  echo "## $s, seed $SEED"
  "$CDAS" compare "$OUT/${s}_eig_bernoulli_seed$SEED:eig_bernoulli" "$OUT/${s}_alone_ancestral_seed$SEED:das" \
    "$OUT/${s}_alone_ddim8_seed$SEED:das" "$OUT/${s}_alone_ddim32_seed$SEED:das"
done
