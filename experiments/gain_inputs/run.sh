#!/usr/bin/env bash
# Per-action gain maps as inputs of rho and nu, on tuning trials (seed 1): rho alone (N = 1,
# alpha = 0: one unguided plan, its first action executed) against the teacher it imitates,
# Algorithm 1 (nu ranks the plans, no hand-built term) and D-AS with the shipped ranker, each with
# and without the gain maps, in 8x8 sigma 0.35 and 0.5 and J3 k4 sigma 0.35 (docs/experiments/gain_inputs.md).
# Every step skips what is already there, so a killed run resumes. The rho trained on eig_rollout's
# episodes without gain maps comes from experiments/search_improved_targets/run.sh.
# Times on 2 cores: data 1 min per EIG setting (eig_rollout's: 36 min), each rho 7-10 min, each
# nu 2 min, evaluations 1-6 min each (about 40 min in all).
set -euo pipefail
cd "$(dirname "$0")/../.."
CDAS=${CDAS:-build/bin/cdas}
E=experiments/gain_inputs/configs
OUT=runs/gain_inputs
J=8x8_J3k4_sigma0.35
mkdir -p "$OUT"
for data in configs/data/8x8_sigma0.35.yaml configs/data/8x8_sigma0.5.yaml configs/data/$J.yaml \
            configs/data/${J}_eig_rollout.yaml; do
  [ -f "$("$CDAS" config --config "$data" --key data.out)" ] || scripts/generate_shards.sh "$data" 10 --set threads=1
done
for c in 8x8_sigma0.35_gain_trajectory 8x8_sigma0.35_gain_return 8x8_sigma0.5_gain_trajectory 8x8_sigma0.5_gain_return \
         ${J}_eig_rollout_gain_trajectory; do
  [ -f "checkpoints/$c/checkpoint.pt" ] || "$CDAS" train -q --config "configs/train/$c.yaml"
done
for s in 8x8_sigma0.35 8x8_sigma0.5; do  # twice the training budget
  [ -f "$OUT/${s}_gain16k_trajectory/checkpoint.pt" ] || "$CDAS" train -q --config "configs/train/${s}_gain_trajectory.yaml" \
    --set train.steps=16000 --set train.out="$OUT/${s}_gain16k_trajectory"
done
for c in ${J}_eig_gain_trajectory ${J}_gain_return; do
  [ -f "$OUT/$c/checkpoint.pt" ] || "$CDAS" train -q --config "$E/$c.yaml"
done
[ -f "runs/lookahead/${J}_eig_rollout_trajectory/checkpoint.pt" ] || experiments/search_improved_targets/run.sh

run() {  # name, config, then cdas evaluate options
  local name=$1 config=$2; shift 2
  [ -f "$OUT/$name/results.json" ] ||
    "$CDAS" evaluate -q --config "$config" --set seed=1 --set eval.plots=false --set eval.out_dir="$OUT/$name" "$@" > /dev/null
}
alone=(--set planner.samples=1 --set planner.alpha=0 --set planner.das.rollout_weight=0 --set planner.das.gain_weight=0)
alg1=(--set planner.das.return_weight=1 --set planner.das.rollout_weight=0 --set planner.das.gain_weight=0)
only=(--set "eval.policies=[das]")
rows() { local out=(); for r in "$@"; do out+=("$OUT/$r"); done; "$CDAS" compare "${out[@]}"; }

for s in 8x8_sigma0.35 8x8_sigma0.5; do
  C=configs/eval/$s.yaml
  rho=(--set planner.trajectory=checkpoints/${s}_gain_trajectory)
  nu=(--set planner.return=checkpoints/${s}_gain_return)
  run "${s}_seed1" $C "${alone[@]}" --set "eval.policies=[das,eig_bernoulli]"
  run "${s}_gain_seed1" $C "${alone[@]}" "${only[@]}" "${rho[@]}"
  run "${s}_gain_steps32_seed1" $C "${alone[@]}" "${only[@]}" "${rho[@]}" --set planner.das.steps=32
  run "${s}_gain16k_seed1" $C "${alone[@]}" "${only[@]}" --set planner.trajectory=$OUT/${s}_gain16k_trajectory
  run "alg1_${s}_shipped_seed1" $C "${alg1[@]}" "${only[@]}"
  run "alg1_${s}_gain_nu_seed1" $C "${alg1[@]}" "${only[@]}" "${rho[@]}" "${nu[@]}"
  extra=()
  if [ $s = 8x8_sigma0.35 ]; then
    run "alg1_${s}_gain_seed1" $C "${alg1[@]}" "${only[@]}" "${rho[@]}"
    run "das_${s}_shipped_seed1" $C "${only[@]}"
    run "das_${s}_gain_seed1" $C "${only[@]}" "${rho[@]}"
    extra=("alg1_${s}_gain_seed1:das" "das_${s}_shipped_seed1:das" "das_${s}_gain_seed1:das")
  fi
  rows "${s}_seed1:eig_bernoulli" "${s}_seed1:das" "${s}_gain_seed1:das" "${s}_gain_steps32_seed1:das" "${s}_gain16k_seed1:das" \
       "alg1_${s}_shipped_seed1:das" \
       "alg1_${s}_gain_nu_seed1:das" "${extra[@]}"
done

C=configs/eval/$J.yaml
rollout_rho=(--set planner.trajectory=checkpoints/${J}_eig_rollout_gain_trajectory)
eig_rho=(--set planner.trajectory=$OUT/${J}_eig_gain_trajectory)
run "${J}_seed1" $C "${alone[@]}" --set rollout.samples=64 --set planner.trajectory=runs/lookahead/${J}_eig_rollout_trajectory \
  --set "eval.policies=[das,eig_bernoulli,eig_rollout]"
run "${J}_gain_seed1" $C "${alone[@]}" "${only[@]}" "${rollout_rho[@]}"
run "${J}_shipped_alone_seed1" $C "${alone[@]}" "${only[@]}"
run "${J}_eig_gain_seed1" $C "${alone[@]}" "${only[@]}" "${eig_rho[@]}"
rows "${J}_seed1:eig_bernoulli" "${J}_seed1:eig_rollout" "${J}_shipped_alone_seed1:das" "${J}_eig_gain_seed1:das" \
     "${J}_seed1:das" "${J}_gain_seed1:das"
fifty=(--set eval.trials=50)
run "alg1_${J}_shipped_seed1" $C "${fifty[@]}" "${alg1[@]}" "${only[@]}"
run "alg1_${J}_eig_gain_seed1" $C "${fifty[@]}" "${alg1[@]}" "${only[@]}" "${eig_rho[@]}"
run "alg1_${J}_gain_seed1" $C "${fifty[@]}" "${alg1[@]}" "${only[@]}" "${rollout_rho[@]}"
run "alg1_${J}_gain_nu_seed1" $C "${fifty[@]}" "${alg1[@]}" "${only[@]}" "${rollout_rho[@]}" --set planner.return=$OUT/${J}_gain_return
run "das_${J}_shipped_seed1" $C "${fifty[@]}" "${only[@]}"
run "das_${J}_eig_gain_seed1" $C "${fifty[@]}" "${only[@]}" "${eig_rho[@]}"
run "das_${J}_gain_seed1" $C "${fifty[@]}" "${only[@]}" "${rollout_rho[@]}"
# eig_bernoulli and eig_rollout (256 and 64 samples) on the same 50 trials: experiments/search_improved_targets/run.sh
"$CDAS" compare runs/lookahead/teacher:eig_bernoulli runs/lookahead/new_models:eig_rollout runs/lookahead/teacher:eig_rollout \
  "$OUT/alg1_${J}_shipped_seed1:das" "$OUT/alg1_${J}_eig_gain_seed1:das" "$OUT/alg1_${J}_gain_seed1:das" \
  "$OUT/alg1_${J}_gain_nu_seed1:das" "$OUT/das_${J}_shipped_seed1:das" "$OUT/das_${J}_eig_gain_seed1:das" "$OUT/das_${J}_gain_seed1:das"
