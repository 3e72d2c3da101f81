#!/usr/bin/env bash
# nu regressed onto search values (train.return_target) in place of the teacher's realised return,
# on tuning trials (seed 1): Algorithm 1 (the gain-map rho samples, nu alone ranks the plans, no
# hand-built term) with the gain-map nu of the paper's target and with the rollout and plan-gain
# targets, in 8x8 sigma 0.35 and 0.5 and J3 k4 sigma 0.35 and 0.5 (docs/experiments/search_values.md).
# Every step skips what is already there, so a killed run resumes. Needs the data and checkpoints
# of experiments/gain_inputs/run.sh. Times on 2 cores: each nu 3-15 min (mostly its targets),
# each evaluation 2-6 min; about 2 hours in all.
set -euo pipefail
cd "$(dirname "$0")/../.."
CDAS=${CDAS:-build/bin/cdas}
E=experiments/search_values/configs
OUT=runs/search_values
G=runs/gain_inputs
mkdir -p "$OUT"
for c in "$E"/*.yaml; do
  c=$(basename "$c" .yaml)
  [ -f "$OUT/$c/checkpoint.pt" ] || "$CDAS" train -q --config "$E/$c.yaml" --set threads=2
done

run() {  # name, config, then cdas evaluate options
  local name=$1 config=$2; shift 2
  [ -f "$OUT/$name/results.json" ] ||
    "$CDAS" evaluate -q --config "$config" --set seed=1 --set eval.plots=false --set eval.out_dir="$OUT/$name" "$@" > /dev/null
}
alg1=(--set planner.das.return_weight=1 --set planner.das.rollout_weight=0 --set planner.das.gain_weight=0 --set "eval.policies=[das]")
table() {  # setting, rho, the nu of the paper's target, then the names of the search-value nus
  local s=$1 rho=$2 paper=$3; shift 3
  local C=configs/eval/$s.yaml
  run "${s}_seed1" "$C" --set "eval.policies=[eig_bernoulli]"
  run "alg1_${s}_gain_nu_seed1" "$C" "${alg1[@]}" --set planner.trajectory="$rho" --set planner.return="$paper"
  local rows=("$OUT/${s}_seed1:eig_bernoulli" "${shipped_das[@]}" "$OUT/alg1_${s}_gain_nu_seed1:das")
  for nu in "$@"; do
    run "alg1_${s}_${nu}_nu_seed1" "$C" "${alg1[@]}" --set planner.trajectory="$rho" --set planner.return="$OUT/${s}_${nu}_return"
    rows+=("$OUT/alg1_${s}_${nu}_nu_seed1:das")
  done
  echo "## $s, tuning trials (seed 1)"
  "$CDAS" compare "${rows[@]}"
}
shipped_das=()
table 8x8_sigma0.35 checkpoints/8x8_sigma0.35_gain_trajectory checkpoints/8x8_sigma0.35_gain_return \
  rollout plan_gain rollout_centred rollout_centred8
table 8x8_sigma0.5 checkpoints/8x8_sigma0.5_gain_trajectory checkpoints/8x8_sigma0.5_gain_return \
  rollout rollout_centred rollout_centred8
# In the teams the shipped D-AS (the rollout ranker) runs on the same trials.
J=8x8_J3k4_sigma0.35
run "${J}_seed1" configs/eval/$J.yaml --set "eval.policies=[eig_bernoulli,das]"
shipped_das=("$OUT/${J}_seed1:das")
table 8x8_J3k4_sigma0.35 checkpoints/8x8_J3k4_sigma0.35_eig_rollout_gain_trajectory $G/8x8_J3k4_sigma0.35_gain_return \
  rollout rollout_centred rollout_centred8
shipped_das=()
table 8x8_J3k4_sigma0.5 checkpoints/8x8_J3k4_sigma0.5_gain_trajectory checkpoints/8x8_J3k4_sigma0.5_return \
  rollout_centred

# Guidance off (alpha = 0: nu only ranks), and the hand-built rollout ranker on the same proposals.
S=8x8_sigma0.5
run "alg1_${S}_rollout_nu_alpha0_seed1" configs/eval/$S.yaml "${alg1[@]}" --set planner.alpha=0 \
  --set planner.trajectory=checkpoints/${S}_gain_trajectory --set planner.return=$OUT/${S}_rollout_return
run "alg1_${S}_rollout_centred_nu_alpha0_seed1" configs/eval/$S.yaml "${alg1[@]}" --set planner.alpha=0 \
  --set planner.trajectory=checkpoints/${S}_gain_trajectory --set planner.return=$OUT/${S}_rollout_centred_return
run "das_${S}_gain_rho_rollout_ranker_seed1" configs/eval/$S.yaml --set "eval.policies=[das]" \
  --set planner.das.return_weight=0 --set planner.das.rollout_weight=1 --set planner.das.gain_weight=0 \
  --set planner.trajectory=checkpoints/${S}_gain_trajectory
echo "## $S, guidance off and the hand-built ranker, tuning trials (seed 1)"
"$CDAS" compare "$OUT/${S}_seed1:eig_bernoulli" "$OUT/alg1_${S}_rollout_nu_alpha0_seed1:das" \
  "$OUT/alg1_${S}_rollout_centred_nu_alpha0_seed1:das" "$OUT/das_${S}_gain_rho_rollout_ranker_seed1:das"
