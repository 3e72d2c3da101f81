#!/usr/bin/env bash
# Regenerates the results of docs/results.md from scratch: the data of each setting, its models
# (rho, nu, d), the guidance scale alpha of D-AS chosen on tuning trials (seed 1), the test runs
# (seed 0) of every policy with that alpha, then one table over every setting.
# Usage: scripts/reproduce_results.sh [setting ...]   (default: every setting below)
#        SKIP_TRAIN=1 keeps the shipped checkpoints (and skips the data they need).
# Times on the 2-core development machine, one thread per job, two jobs sharing the cores:
#   data: 8x8 20k episodes 50-200 s (sigma 0.2 Gaussian EIG .. sigma 0.5 bernoulli EIG);
#         J3 k4 10k x 64 steps 130-340 s; 1x16 5000 episodes under 10 s
#   models per setting: rho 8000 steps 610-710 s alone, about 1400 s with another job; nu, d 1 min
#   tuning (D-AS and EIG, two alphas): 50 trials 5-30 min (8x8), 200 trials about 15 min (1x16)
#   test runs (every policy): 8x8 100 trials 20-90 min a setting, most of it D-AS, CD-AS and
#         CAST; 1x16 200 trials about 20 min; eig_rollout (the sigma >= 0.35 configs) 30-240 ms a
#         decision, under 5 min a setting
set -euo pipefail
cd "$(dirname "$0")/.."
CDAS=${CDAS:-build/bin/cdas}
settings=("$@")
[ ${#settings[@]} -gt 0 ] || settings=(8x8_sigma0.0625 8x8_sigma0.2 8x8_sigma0.35 8x8_sigma0.5 8x8_J3k4_sigma0.0625 8x8_J3k4_sigma0.35 8x8_J3k4_sigma0.5
                                       1x16_sigma0.0625 1x16_sigma0.2)

TIMED_TAG=reproduce
# shellcheck source=scripts/common.sh
source scripts/common.sh
# The table is Algorithm 1 (D-AS and CD-AS rank their plans by nu, CD-AS less 0.1 * travel), whatever the
# configs ship beyond it; experiments/rankers/reproduce_rankers.sh (D-AS) and reproduce_steps.sh (CD-AS) rerun what they ship.
source scripts/algorithm1.sh
ALGORITHM1=("${DAS_ALGORITHM1[@]}" "${CDAS_ALGORITHM1[@]}")

for s in "${settings[@]}"; do
  if [ -z "${SKIP_TRAIN:-}" ]; then
    for m in trajectory return distance; do
      cfg=configs/train/${s}_$m.yaml
      data=$("$CDAS" config --config "$cfg" --key train.data)
      [ -f "$data" ] || timed "generate $(basename "$data")" "$CDAS" generate -q --config "configs/data/$(basename "$data" .h5).yaml"
      timed "train ${s}_$m" "$CDAS" train -q --overwrite --config "$cfg"
    done
  fi
  # Tuning trials (seed 1): the guidance scale of D-AS, the one with fewer censored measurements.
  trials=50; [ "${s#1x16}" != "$s" ] && trials=200
  for a in 3 10; do
    timed "tune $s alpha $a" "$CDAS" evaluate -q --config "configs/eval/$s.yaml" --set seed=1 --set eval.trials=$trials \
      --set 'eval.policies=[das, eig]' "${ALGORITHM1[@]}" --set planner.alpha=$a --set eval.plots=false --set eval.out_dir=runs/tune/${s}_a$a
  done
  alpha=$(/usr/bin/python3 scripts/pick_best.py --policy das 3=runs/tune/${s}_a3/results.json 10=runs/tune/${s}_a10/results.json)
  shipped=$("$CDAS" config --config "configs/eval/$s.yaml" --key planner.alpha)
  echo "[reproduce] $s: alpha $alpha chosen on tuning trials (the shipped config has $shipped)"
  # Test trials (seed 0): every config of the setting (c_s = 50, the lossy team) with that alpha.
  for cfg in configs/eval/$s.yaml configs/eval/${s}_*.yaml; do
    [ -f "$cfg" ] || continue
    timed "evaluate $(basename "$cfg" .yaml)" "$CDAS" evaluate -q --config "$cfg" "${ALGORITHM1[@]}" --set planner.alpha=$alpha
  done
done
/usr/bin/python3 scripts/results_table.py runs/eval/*/results.json > runs/results_table.md
echo "[reproduce] table: runs/results_table.md"
