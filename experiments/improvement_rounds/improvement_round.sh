#!/usr/bin/env bash
# One improvement round of a planner on its own data, for one setting, with one of three recipes:
#   select (experiments/improvement_rounds/configs/<setting>_round<r>_*.yaml): D-AS with round r-1's trajectory model
#     generates episodes, the behaviour policy (EIG) runs the same scenarios (the same config with
#     data.policy eig), `cdas select` keeps the D-AS episodes that recovered no later than EIG did
#     on their scenario and appends the teacher's reference episodes, and rho is fine-tuned on that mix.
#   rollin (experiments/improvement_rounds/configs/<setting>_rollin<r>_*.yaml): D-AS with round r-1's model acts for the
#     first m measurements of each episode (data.rollin_policy), then the teacher, whose
#     measurements alone are recorded; rho is fine-tuned on those.
#   dagger (experiments/improvement_rounds/configs/<setting>_dagger<r>_*.yaml): the roll-in episodes of round r-1's model,
#     aggregated with the data round r-1 trained on (round 0: configs/train/<setting>_trajectory.yaml's
#     train.data), into this round's train.data; rho is fine-tuned on the aggregate.
# Then D-AS with the new rho runs the setting's test trials (seed 0; everything else as shipped).
# Round 0 is the shipped model (trained on the EIG episodes). Usage:
#   experiments/improvement_rounds/improvement_round.sh SETTING ROUND [select|rollin|dagger]   e.g. experiments/improvement_rounds/improvement_round.sh 8x8_sigma0.35 1
# THREADS=1 runs every step on one thread (the configs say 0: all cores). Steps already done (their
# output exists) are skipped, so a killed round continues where it stopped.
# Then: cdas compare runs/rounds/<setting>_round0:das runs/rounds/<setting>_<recipe round>:das
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/algorithm1.sh
CDAS=${CDAS:-build/bin/cdas}
threads=${THREADS:+--set threads=$THREADS}
s=$1 r=$2 recipe=${3:-select}
[ "$r" -ge 1 ] || { echo "improvement_round: ROUND must be 1 or more (round 0 is the shipped model)" >&2; exit 2; }
case $recipe in
  select) name=round ;;
  rollin | dagger) name=$recipe ;;
  *) echo "improvement_round: RECIPE '$recipe' is not select, rollin or dagger" >&2; exit 2 ;;
esac
data_cfg=experiments/improvement_rounds/configs/${s}_$name${r}_data.yaml train_cfg=experiments/improvement_rounds/configs/${s}_$name${r}_trajectory.yaml
prev_train_cfg=configs/train/${s}_trajectory.yaml
[ "$r" -eq 1 ] || prev_train_cfg=experiments/improvement_rounds/configs/${s}_$name$((r - 1))_trajectory.yaml
for f in "$data_cfg" "$train_cfg" "$prev_train_cfg" "configs/eval/$s.yaml" "configs/data/$s.yaml"; do
  [ -f "$f" ] || { echo "improvement_round: no $f" >&2; exit 2; }
done
TIMED_TAG=round
# shellcheck source=scripts/common.sh
source scripts/common.sh
key() { "$CDAS" config --config "$1" --key "$2"; }
episodes=$(key "$data_cfg" data.out) ckpt=$(key "$train_cfg" train.out)
case $recipe in
  select)
    kept=${episodes%.h5}_kept.h5 paired=${episodes%.h5}_eig.h5
    # The teacher's episodes appended to the kept ones: the first 2000 of the round-0 data (each
    # episode is seeded alone, so they are those of the full file).
    reference=datasets/${s}_reference2000.h5
    [ -f "$reference" ] || timed "generate the EIG reference" "$CDAS" generate -q $threads --config "configs/data/$s.yaml" \
      --set data.episodes=2000 -o "$reference"
    [ -f "$episodes" ] || timed "generate $episodes (D-AS, round $((r - 1)) models)" "$CDAS" generate $threads --config "$data_cfg"
    [ -f "$paired" ] || timed "generate $paired (EIG on the same scenarios)" "$CDAS" generate -q $threads --config "$data_cfg" \
      --set data.policy=eig -o "$paired"
    [ -f "$kept" ] || timed "select" "$CDAS" select "$episodes" --paired-with "$paired" --append "$reference" -o "$kept" ;;
  rollin | dagger)
    [ -f "$episodes" ] || timed "generate $episodes (teacher after a D-AS roll-in, round $((r - 1)) models)" \
      "$CDAS" generate $threads --config "$data_cfg"
    if [ "$recipe" = dagger ]; then
      aggregate=$(key "$train_cfg" train.data) previous=$(key "$prev_train_cfg" train.data)
      [ -f "$previous" ] || [ "$r" -gt 1 ] || timed "generate $previous (round 0's data)" "$CDAS" generate -q $threads \
        --config "configs/data/$s.yaml"
      # Every roll-in episode (never recovered ones count at steps + 1), then all the previous data.
      [ -f "$aggregate" ] || timed "aggregate" "$CDAS" select "$episodes" --append "$previous" -o "$aggregate" \
        --recovered-within $(($(key "$data_cfg" data.steps) + 1))
    fi ;;
esac
[ -f "$ckpt/checkpoint.pt" ] || timed "fine-tune $ckpt" "$CDAS" train -q --config "$train_cfg"

eval_round() {  # test trials of D-AS (Algorithm 1, as docs/results.md's rounds) with the trajectory model $2, into runs/rounds/<setting>_$1
  local out=runs/rounds/${s}_$1
  [ -f "$out/results.json" ] || timed "evaluate D-AS $1" "$CDAS" evaluate -q $threads --config "configs/eval/$s.yaml" \
    "${DAS_ALGORITHM1[@]}" \
    --set "planner.trajectory=$2" --set "eval.policies=[das,eig,eig_bernoulli]" --set eval.plots=false \
    --set "eval.out_dir=$out"
}
eval_round round0 "checkpoints/${s}_trajectory"
eval_round "$name$r" "$ckpt"
"$CDAS" compare "runs/rounds/${s}_round0:das" \
  $(for ((k = 1; k <= r; ++k)); do [ -f "runs/rounds/${s}_$name$k/results.json" ] && echo "runs/rounds/${s}_$name$k:das"; done)
