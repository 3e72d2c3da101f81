# Trains checkpoints/8x8_J3k4_sigma0.5_gain_rollout_return: nu reading the gain maps, regressed onto the rollout values of
# 4 first actions per window (centred per window) (trainers/README.md); see checkpoints/README.md
base: configs/train/8x8_J3k4_sigma0.5_return.yaml
model: {state: belief_position_gain}
threads: 2  # the targets' rollouts use both cores (their values do not depend on it; training's sums do)
train:
  return_target: rollout
  target_alternatives: 3
  target_samples: 64
  target_horizon: 40
  target_k: 4
  target_centre: true
  target_episodes: 4000
  out: checkpoints/8x8_J3k4_sigma0.5_gain_rollout_return
