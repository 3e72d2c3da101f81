#!/usr/bin/env bash
# Per-action gain maps as inputs of rho: rho alone (N = 1, alpha = 0: one unguided plan, its first
# action executed) against the teacher it imitates, on tuning trials (SEED=1), with and without the
# gain maps, in 8x8 sigma 0.35 and 0.5 (teacher: bernoulli EIG) and J3 k4 sigma 0.35 (teacher:
# eig_rollout at 64 samples, whose episodes that rho learns from). Every step skips what is already
# there, so a killed run resumes. Data: scripts/generate_shards.sh on the data configs named below.
# Times on 2 cores: each rho 7-10 min, each evaluation 1-3 min.
set -euo pipefail
cd "$(dirname "$0")/../.."
CDAS=${CDAS:-build/bin/cdas}
SEED=${SEED:-1}
TRIALS=${TRIALS:-100}
E=experiments/gain_inputs/configs
OUT=runs/gain_inputs
mkdir -p "$OUT"
for data in configs/data/8x8_sigma0.35.yaml configs/data/8x8_sigma0.5.yaml \
            experiments/search_improved_targets/configs/8x8_J3k4_sigma0.35_eig_rollout_data.yaml; do
  out=$("$CDAS" config --config "$data" --key data.out)
  [ -f "$out" ] || scripts/generate_shards.sh "$data" 10 --set threads=1
done
for s in 8x8_sigma0.35 8x8_sigma0.5 8x8_J3k4_sigma0.35; do
  [ -f "$OUT/${s}_gain_trajectory/checkpoint.pt" ] || "$CDAS" train -q --config "$E/${s}_gain_trajectory.yaml"
done
alone=(--set planner.samples=1 --set planner.alpha=0 --set planner.das.rollout_weight=0 --set planner.das.gain_weight=0
       --set seed="$SEED" --set eval.trials="$TRIALS" --set eval.plots=false)
run() {  # name, config, then cdas evaluate options
  local name=$1 config=$2; shift 2
  [ -f "$OUT/$name/results.json" ] || "$CDAS" evaluate -q --config "$config" --set eval.out_dir="$OUT/$name" "$@"
}
for s in 8x8_sigma0.35 8x8_sigma0.5; do
  run "${s}_seed$SEED" configs/eval/$s.yaml "${alone[@]}" --set "eval.policies=[das,eig_bernoulli]"
  run "${s}_gain_seed$SEED" configs/eval/$s.yaml "${alone[@]}" --set "eval.policies=[das]" \
    --set planner.trajectory="$OUT/${s}_gain_trajectory"
  "$CDAS" compare "$OUT/${s}_seed$SEED:eig_bernoulli" "$OUT/${s}_seed$SEED:das" "$OUT/${s}_gain_seed$SEED:das"
done
J=8x8_J3k4_sigma0.35
run "${J}_seed$SEED" configs/eval/$J.yaml "${alone[@]}" --set rollout.samples=64 \
  --set planner.trajectory=runs/lookahead/${J}_eig_rollout_trajectory --set "eval.policies=[das,eig_bernoulli,eig_rollout]"
run "${J}_gain_seed$SEED" configs/eval/$J.yaml "${alone[@]}" --set "eval.policies=[das]" \
  --set planner.trajectory="$OUT/${J}_gain_trajectory"
"$CDAS" compare "$OUT/${J}_seed$SEED:eig_rollout" "$OUT/${J}_seed$SEED:eig_bernoulli" "$OUT/${J}_seed$SEED:das" "$OUT/${J}_gain_seed$SEED:das"
