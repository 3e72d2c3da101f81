#!/usr/bin/env bash
# Regenerates the test-trial cells of docs/experiments/rankers.md § D-AS by ranker and the eig_rollout table of
# docs/experiments/rankers.md § Ties among the candidates: D-AS with its plans ranked by their information gain or by the
# rollout value of their first action (beyond the paper), with EIG and eig_bernoulli on the same
# trials, then the paired differences (cdas compare). The shipped checkpoints are used as they are.
# Usage: experiments/rankers/reproduce_rankers.sh [run ...]   (default: every run below; names as in the list)
#        TRIALS=n overrides every run's trial count (a smoke run); OUT=dir (default runs/rankers).
# Times on the 2-core development machine, two threads: eig_rollout 1-8 min a setting (200 trials);
# D-AS 8x8 one agent 2-10 min, J3 k4 12-30 min (100 trials), 16x16 25-35 min (50 trials).
set -euo pipefail
cd "$(dirname "$0")/../.."
CDAS=${CDAS:-build/bin/cdas}
OUT=${OUT:-runs/rankers}
# Every ranker below is set by the shared planner.* keys, so the D-AS ranker and steps a config ships (planner.das)
# are cleared: these runs are at the shared planner.steps, as they ran.
SHARED='--set planner.das.steps=0 --set planner.das.return_weight=-1 --set planner.das.gain_weight=-1 --set planner.das.gain_discount=-1 --set planner.das.rollout_weight=-1'
GAIN="$SHARED --set planner.return_weight=0 --set planner.gain_weight=1"
ROLLOUT="$SHARED --set planner.return_weight=0 --set planner.rollout_weight=1 --set rollout.draws=targets --set rollout.samples=256 --set rollout.horizon=40"
NU="$SHARED"
EIGS='--set eval.policies=[eig,eig_bernoulli,eig_rollout] --set eval.trials=200'
# name | config | extra keys (the seed-0 test trials unless a seed is set)
runs=(
  "gain_8x8_s0625|8x8_sigma0.0625|$GAIN --set eval.policies=[das,eig,eig_bernoulli]"
  "rollout_8x8_s0625|8x8_sigma0.0625|$ROLLOUT --set eval.policies=[das,eig,eig_bernoulli]"
  "gain_8x8_s035|8x8_sigma0.35|$GAIN --set planner.gain_discount=0.5 --set eval.policies=[das,eig,eig_bernoulli]"
  "gain_J3k4_s0625|8x8_J3k4_sigma0.0625|$GAIN --set eval.policies=[das,eig,eig_bernoulli]"
  "rollout_J3k4_s0625|8x8_J3k4_sigma0.0625|$ROLLOUT --set eval.policies=[das,eig,eig_bernoulli]"
  "gain_lossy|8x8_J3k4_sigma0.0625_lossy|$GAIN --set eval.policies=[das,eig,eig_bernoulli]"
  "gain_J3k4_s035|8x8_J3k4_sigma0.35|$GAIN --set planner.gain_discount=0.5 --set eval.policies=[das,eig,eig_bernoulli]"
  "rollout_J3k4_s035|8x8_J3k4_sigma0.35|$ROLLOUT --set eval.policies=[das,eig,eig_bernoulli]"
  "rollout_J3k4_s035_seed2|8x8_J3k4_sigma0.35|$ROLLOUT --set seed=2 --set eval.policies=[das,eig,eig_bernoulli,eig_rollout]"
  "gain_J3k4_s035_seed2|8x8_J3k4_sigma0.35|$GAIN --set planner.gain_discount=0.5 --set seed=2 --set eval.policies=[das,eig_bernoulli]"
  "rollout_J3k4_s05|8x8_J3k4_sigma0.5|$ROLLOUT --set eval.policies=[das,eig,eig_bernoulli]"
  "rollout_J3k4_s05_seed2|8x8_J3k4_sigma0.5|$ROLLOUT --set seed=2 --set eval.policies=[das,eig_bernoulli]"
  # 2026-12-18: the shipped rankers' choice where tuning read level (fresh seed-2 trials), and J3 k4 sigma 0.5's horizon (tuning)
  "gain_8x8_s0625_seed2|8x8_sigma0.0625|$GAIN --set seed=2 --set eval.policies=[das,eig,eig_bernoulli]"
  "rollout_8x8_s0625_seed2|8x8_sigma0.0625|$ROLLOUT --set seed=2 --set eval.policies=[das,eig,eig_bernoulli]"
  "nu_8x8_s0625_seed2|8x8_sigma0.0625|$NU --set seed=2 --set eval.policies=[das,eig,eig_bernoulli]"
  "gain_J3k4_s0625_seed2|8x8_J3k4_sigma0.0625|$GAIN --set seed=2 --set eval.policies=[das,eig,eig_bernoulli]"
  "rollout_J3k4_s0625_seed2|8x8_J3k4_sigma0.0625|$ROLLOUT --set seed=2 --set eval.policies=[das,eig,eig_bernoulli]"
  "nu_J3k4_s0625_seed2|8x8_J3k4_sigma0.0625|$NU --set seed=2 --set eval.policies=[das,eig,eig_bernoulli]"
  "rollout_h40_J3k4_s05_tune|8x8_J3k4_sigma0.5|$ROLLOUT --set seed=1 --set eval.trials=40 --set eval.policies=[das,eig_bernoulli]"
  "rollout_h80_J3k4_s05_tune|8x8_J3k4_sigma0.5|$ROLLOUT --set rollout.horizon=80 --set seed=1 --set eval.trials=40 --set eval.policies=[das,eig_bernoulli]"
  # 2026-12-18: D-AS as the configs ship it (the ranker above and 8 sampling steps): tuning trials against the
  # 32-step tuning runs (gain_8x8_s035_tune is the 2026-12-18), then the test trials and fresh seed-2 trials
  "steps8_8x8_s035_tune|8x8_sigma0.35|--set seed=1 --set eval.trials=50 --set eval.policies=[das,eig,eig_bernoulli]"
  "steps8_J3k4_s0625_tune|8x8_J3k4_sigma0.0625|--set seed=1 --set eval.trials=50 --set eval.policies=[das,eig,eig_bernoulli]"
  "steps8_J3k4_s035_tune|8x8_J3k4_sigma0.35|--set seed=1 --set eval.trials=40 --set eval.policies=[das,eig_bernoulli]"
  "steps8_J3k4_s05_tune|8x8_J3k4_sigma0.5|--set seed=1 --set eval.trials=40 --set eval.policies=[das,eig_bernoulli]"
  "steps8_lossy_tune|8x8_J3k4_sigma0.0625_lossy|--set seed=1 --set eval.trials=50 --set eval.policies=[das,eig,eig_bernoulli]"
  "steps8_8x8_s05_tune|8x8_sigma0.5|--set seed=1 --set eval.trials=50 --set eval.policies=[das,eig_bernoulli]"
  "steps32_8x8_s05_tune|8x8_sigma0.5|--set planner.das.steps=0 --set seed=1 --set eval.trials=50 --set eval.policies=[das,eig_bernoulli]"
  "shipped_8x8_s035|8x8_sigma0.35|--set eval.policies=[das,eig,eig_bernoulli]"
  "shipped_J3k4_s0625|8x8_J3k4_sigma0.0625|--set eval.policies=[das,eig,eig_bernoulli]"
  "shipped_J3k4_s035|8x8_J3k4_sigma0.35|--set eval.policies=[das,eig,eig_bernoulli]"
  "shipped_J3k4_s035_seed2|8x8_J3k4_sigma0.35|--set seed=2 --set eval.policies=[das,eig_bernoulli]"
  "shipped_J3k4_s05|8x8_J3k4_sigma0.5|--set eval.policies=[das,eig,eig_bernoulli]"
  "shipped_lossy|8x8_J3k4_sigma0.0625_lossy|--set eval.policies=[das,eig,eig_bernoulli]"
  "shipped_8x8_s05|8x8_sigma0.5|--set eval.policies=[das,eig,eig_bernoulli]"
  "shipped_lossy_seed2|8x8_J3k4_sigma0.0625_lossy|--set seed=2 --set eval.policies=[das,eig,eig_bernoulli]"
  "steps32_lossy_seed2|8x8_J3k4_sigma0.0625_lossy|--set planner.das.steps=0 --set seed=2 --set eval.policies=[das,eig,eig_bernoulli]"
  # 2026-12-18: CD-AS at c_s = 50 in the two teams, as the configs ship it (gain - 0.02 * travel), on the test trials
  "cdas_gain_J3k4_s0625_cs50|8x8_J3k4_sigma0.0625_cs50|--set eval.policies=[cdas,eig,eig_bernoulli]"
  "cdas_gain_lossy_cs50|8x8_J3k4_sigma0.0625_lossy_cs50|--set eval.policies=[cdas,eig,eig_bernoulli]"
  "eig_rollout_8x8_s0625|8x8_sigma0.0625|$EIGS $ROLLOUT"
  "eig_rollout_8x8_s02|8x8_sigma0.2|$EIGS $ROLLOUT"
  "eig_rollout_8x8_s035|8x8_sigma0.35|$EIGS"
  "eig_rollout_8x8_s05|8x8_sigma0.5|$EIGS"
  "eig_rollout_J3k4_s0625|8x8_J3k4_sigma0.0625|$EIGS $ROLLOUT"
  "eig_rollout_lossy|8x8_J3k4_sigma0.0625_lossy|$EIGS $ROLLOUT"
  "eig_rollout_J3k4_s035|8x8_J3k4_sigma0.35|$EIGS"
  "eig_rollout_J3k4_s05|8x8_J3k4_sigma0.5|$EIGS"
)
wanted=("$@")
TIMED_TAG=rankers
# shellcheck source=scripts/common.sh
source scripts/common.sh
for r in "${runs[@]}"; do
  IFS='|' read -r name cfg keys <<< "$r"
  is_wanted "$name" "${wanted[@]}" || continue
  # shellcheck disable=SC2086  # the keys are words on purpose
  timed "$name" "$CDAS" evaluate -q --config "configs/eval/$cfg.yaml" $keys ${TRIALS:+--set eval.trials=$TRIALS} \
    --set eval.plots=false --set eval.out_dir="$OUT/$name"
  base=eig_bernoulli; other=das
  [ "${name#eig_rollout}" != "$name" ] && other=eig_rollout
  [ "${name#cdas}" != "$name" ] && base=eig && other=cdas
  "$CDAS" compare "$OUT/$name:$base" "$OUT/$name:$other" | tail -1
done
# The figure of docs/experiments/shipped_planners.md § The shipped D-AS, from the runs above that exist.
rows=()
for r in "8x8 σ1/16, gain, test|gain_8x8_s0625" "8x8 σ1/16, gain, fresh|gain_8x8_s0625_seed2" \
         "8x8 σ0.35, gain γ0.5, 8 steps, test|shipped_8x8_s035" "J3k4 σ1/16, rollout, 8 steps, test|shipped_J3k4_s0625" \
         "J3k4 σ1/16, rollout, 32 steps, fresh|rollout_J3k4_s0625_seed2" "lossy J3k4, gain, 8 steps, test|shipped_lossy" \
         "J3k4 σ0.35, rollout, 8 steps, test|shipped_J3k4_s035" "J3k4 σ0.35, rollout, 8 steps, fresh|shipped_J3k4_s035_seed2" \
         "J3k4 σ0.5, rollout, 8 steps, test|shipped_J3k4_s05" "J3k4 σ0.5, rollout, 32 steps, fresh|rollout_J3k4_s05_seed2"; do
  label=${r%%|*}; name=${r#*|}
  [ -f "$OUT/$name/results.json" ] && rows+=("$label|$OUT/$name:eig_bernoulli|$OUT/$name:das")
done
plot_paired_rows "Shipped D-AS against eig_bernoulli (test: seed 0; fresh: seed 2)" "$OUT/shipped_das_vs_eig_bernoulli.png" \
  "${rows[@]}"
