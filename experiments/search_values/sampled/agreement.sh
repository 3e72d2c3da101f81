#!/usr/bin/env bash
# How often each nu of run.sh picks the proposal the rollout ranks best, its regret and its rank
# correlation with the rollout (experiments/search_values/agreement.py: Algorithm 1 unguided, 40
# tuning trials), for the shipped search-value nu, the highest-EIG control and each variant.
set -euo pipefail
cd "$(dirname "$0")/../../.."
J=8x8_J3k4_sigma0.35
nus=(checkpoints/${J}_gain_rollout_return runs/search_values/listwise/${J}_centred8_4k_mse_return)
for v in centred8_4k_sampled_t0.2 centred8_4k_sampled_t0.1 centred16_4k_sampled_t0.2 \
         centred8_4k_sampled_t0.2_gat4x2d32 centred8_4k_sampled_t0.2_gat4x2d64; do
  nus+=(runs/search_values/sampled/${J}_${v}_return)
done
for nu in "${nus[@]}"; do
  PYTHONPATH=build/python /usr/bin/python3 experiments/search_values/agreement.py --set planner.alpha=0 --set planner.return="$nu"
done
