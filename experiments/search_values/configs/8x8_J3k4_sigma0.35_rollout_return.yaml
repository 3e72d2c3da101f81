# nu regressed onto the rollout value of each plan's first action (four targets per draw), on the
# first 4,000 of eig_rollout's J3 k4 sigma 0.35 episodes.
base: experiments/gain_inputs/configs/8x8_J3k4_sigma0.35_gain_return.yaml
train:
  return_target: rollout
  target_alternatives: 3
  target_samples: 64
  target_horizon: 40
  target_k: 4
  target_episodes: 4000
  out: runs/search_values/8x8_J3k4_sigma0.35_rollout_return
