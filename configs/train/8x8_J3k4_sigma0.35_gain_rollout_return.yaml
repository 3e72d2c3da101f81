# Trains checkpoints/8x8_J3k4_sigma0.35_gain_rollout_return: nu reading the gain maps, regressed onto the rollout values of
# 8 first actions per window (centred per window) on eig_rollout's episodes (trainers/README.md); see checkpoints/README.md
base: configs/train/8x8_J3k4_sigma0.35_return.yaml
model: {state: belief_position_gain}
threads: 2  # the targets' rollouts use both cores (their values do not depend on it; training's sums do)
train:
  data: datasets/8x8_J3k4_sigma0.35_eig_rollout.h5
  return_target: rollout
  target_alternatives: 7
  target_samples: 64
  target_horizon: 40
  target_k: 4
  target_centre: true
  target_episodes: 8000
  steps: 4000
  out: checkpoints/8x8_J3k4_sigma0.35_gain_rollout_return
