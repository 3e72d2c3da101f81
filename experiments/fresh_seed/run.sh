#!/usr/bin/env bash
# The shipped configs on trials of a seed no choice was made on (seed 3: no tuning, test or fresh
# run before used it), D-AS as shipped against both greedy EIGs, paired. The default settings are
# J3 k4 sigma 1/16 at c_s = 0 and c_s = 50, whose D-AS rankers were chosen on tuning trials and read
# level with EIG on the test trials. Usage: experiments/fresh_seed/run.sh [CONFIG...]; SEED and TRIALS
# override 3 and 100. About 5-10 min per config on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
CDAS=${CDAS:-build/bin/cdas}
SEED=${SEED:-3}
TRIALS=${TRIALS:-100}
OUT=runs/fresh_seed/seed${SEED}_trials$TRIALS
configs=("$@")
[ ${#configs[@]} -gt 0 ] || configs=(8x8_J3k4_sigma0.0625 8x8_J3k4_sigma0.0625_cs50)
mkdir -p "$OUT"
for c in "${configs[@]}"; do
  [ -f "$OUT/$c/results.json" ] || "$CDAS" evaluate -q --config "configs/eval/$c.yaml" --set seed="$SEED" \
    --set eval.trials="$TRIALS" --set eval.plots=false --set "eval.policies=[das,eig,eig_bernoulli]" \
    --set eval.out_dir="$OUT/$c" > /dev/null
  echo "## $c, seed $SEED, $TRIALS trials"
  "$CDAS" compare "$OUT/$c:eig" "$OUT/$c:das"
  "$CDAS" compare "$OUT/$c:eig_bernoulli" "$OUT/$c:das"
done
