#!/usr/bin/env bash
# Regenerates the results of docs/results.md from scratch: the data of each setting, its models
# (rho, nu, d), the tuning runs (seed 1) and the test runs (seed 0), then the table.
# Usage: scripts/reproduce_results.sh [setting ...]   (default: every setting below)
# Times on the 2-core development machine (one thread per training, the other core evaluating):
#   data: 8x8 sigma 0.2 20k episodes 52 s; J3k4 10k x 64 steps 132 s; sigma 0.35 20k 200 s
#   models per setting: rho 8000 steps 610-710 s, nu 24-46 s, d 33-35 s
#   tuning per alpha (50 trials of D-AS and EIG): about 70 s (sigma 0.2) to 150 s (J3k4)
#   test runs (100 trials, every policy): 5-15 min per config, most of it D-AS, CD-AS and CAST
set -euo pipefail
cd "$(dirname "$0")/.."
CDAS=${CDAS:-build/bin/cdas}
settings=("$@")
[ ${#settings[@]} -gt 0 ] || settings=(8x8_sigma0.2 8x8_J3k4_sigma0.0625 8x8_sigma0.35)

timed() { local label=$1; shift; local t0=$SECONDS; "$@"; echo "[reproduce] $label: $((SECONDS - t0)) s"; }

for s in "${settings[@]}"; do
  for m in trajectory return distance; do
    cfg=configs/train/${s}_$m.yaml
    data=$(sed -n 's/^  data: //p' "$cfg")
    [ -f "$data" ] || timed "generate $(basename "$data")" "$CDAS" generate -q --config "configs/data/$(basename "$data" .h5).yaml"
    timed "train ${s}_$m" "$CDAS" train -q --overwrite --config "$cfg"
  done
  # Tuning trials (seed 1): the guidance scale of D-AS. The shipped eval configs carry the choice.
  for a in 3 10 30; do
    timed "tune $s alpha $a" "$CDAS" evaluate -q --config "configs/eval/$s.yaml" --set seed=1 --set eval.trials=50 \
      --set eval.policies=[das,eig] --set planner.alpha=$a --set eval.plots=false --set eval.out_dir=runs/tune/${s}_a$a
  done
done

# Test trials (seed 0), as shipped.
for cfg in configs/eval/8x8_sigma0.2.yaml configs/eval/8x8_sigma0.2_cs50.yaml configs/eval/8x8_J3k4_sigma0.0625.yaml \
           configs/eval/8x8_J3k4_sigma0.0625_cs50.yaml configs/eval/8x8_J3k4_sigma0.0625_lossy.yaml \
           configs/eval/8x8_sigma0.35.yaml configs/eval/8x8_sigma0.35_cs50.yaml; do
  timed "evaluate $(basename "$cfg" .yaml)" "$CDAS" evaluate -q --config "$cfg"
done
/usr/bin/python3 scripts/results_table.py runs/eval/8x8_*/results.json > runs/results_table.md
echo "[reproduce] table: runs/results_table.md"
