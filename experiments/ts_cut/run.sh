#!/usr/bin/env bash
# Thompson sampling with the NATS authors' relative cut (ts.cut: relative, the default) against the
# absolute cut at 1/2 (ts.cut: absolute, the earlier default), with EIG and eig_bernoulli on the same
# trials, in every setting whose results table has a TS row. Test trials are each config's (seed 0);
# SEED=2 gives fresh trials that nothing was chosen on. Skips what is already there.
# Usage: experiments/ts_cut/run.sh   (from anywhere; SEED=2 for the fresh trials)
set -euo pipefail
cd "$(dirname "$0")/../.."
CDAS=${CDAS:-build/bin/cdas}
SEED=${SEED:-0}
OUT=runs/ts_cut/seed$SEED
mkdir -p "$OUT"
for cfg in 1x16_sigma0.0625 1x16_sigma0.2 8x8_sigma0.0625 8x8_sigma0.2 8x8_sigma0.35 8x8_sigma0.5 \
           8x8_J3k4_sigma0.0625 8x8_J3k4_sigma0.0625_lossy 8x8_J3k4_sigma0.35 8x8_J3k4_sigma0.35_cs50 \
           8x8_J3k4_sigma0.5 8x8_J3k4_sigma0.5_cs50 16x16_J3k4_sigma0.0625 16x16_J3k4_sigma0.2; do
  for cut in relative absolute; do
    out=$OUT/${cfg}_$cut
    policies="[eig,eig_bernoulli,ts]"
    [ "$cut" = absolute ] && policies="[ts]"
    [ -f "$out/results.json" ] || "$CDAS" evaluate -q --config configs/eval/$cfg.yaml --set seed="$SEED" \
      --set ts.cut=$cut --set "eval.policies=$policies" --set eval.out_dir="$out" --set eval.plots=false
  done
done
/usr/bin/python3 experiments/ts_cut/table.py "$OUT"
