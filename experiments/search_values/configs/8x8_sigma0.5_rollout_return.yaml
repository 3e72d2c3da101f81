# nu regressed onto the rollout value of each plan's first action (the teacher's and the three
# highest-EIG alternatives), under the window's belief, on the first 4,000 EIG episodes.
base: configs/train/8x8_sigma0.5_gain_return.yaml
train:
  return_target: rollout
  target_alternatives: 3
  target_samples: 64
  target_horizon: 40
  target_k: 1
  target_episodes: 4000
  out: runs/search_values/8x8_sigma0.5_rollout_return
