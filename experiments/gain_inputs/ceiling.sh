#!/usr/bin/env bash
# How much room there is: eig_rollout with a far larger search budget than it ships with (1024 belief
# draws instead of 256, the 64 highest-EIG actions instead of 16, horizon 40) on the first 50 test
# trials (seed 0) of J3 k4 sigma 0.35 and 8x8 sigma 0.5, beside eig_bernoulli and the shipped
# eig_rollout on the same trials. About 16 times the shipped rollout's work per decision:
# 5-10 min per setting on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
CDAS=${CDAS:-build/bin/cdas}
OUT=runs/gain_inputs/ceiling
mkdir -p "$OUT"
for s in 8x8_J3k4_sigma0.35 8x8_sigma0.5; do
  [ -f "$OUT/$s/results.json" ] || "$CDAS" evaluate -q --config configs/eval/$s.yaml --set seed=0 --set eval.trials=50 \
    --set eval.plots=false --set "eval.policies=[eig_bernoulli,eig_rollout]" --set eval.out_dir="$OUT/$s" > /dev/null
  [ -f "$OUT/${s}_large/results.json" ] || "$CDAS" evaluate -q --config configs/eval/$s.yaml --set seed=0 --set eval.trials=50 \
    --set eval.plots=false --set "eval.policies=[eig_rollout]" --set rollout.samples=1024 --set rollout.candidates=64 \
    --set eval.out_dir="$OUT/${s}_large" > /dev/null
  "$CDAS" compare "$OUT/$s:eig_bernoulli" "$OUT/$s:eig_rollout" "$OUT/${s}_large:eig_rollout"
done
