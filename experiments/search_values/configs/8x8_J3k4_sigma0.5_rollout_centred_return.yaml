# nu reading the gain maps, regressed onto the centred rollout values of four first actions per
# window (four targets per draw), on the first 4,000 of the J3 k4 sigma 0.5 bernoulli-EIG episodes.
base: configs/train/8x8_J3k4_sigma0.5_return.yaml
model: {state: belief_position_gain}
train:
  return_target: rollout
  target_alternatives: 3
  target_samples: 64
  target_horizon: 40
  target_k: 4
  target_centre: true
  target_episodes: 4000
  out: runs/search_values/8x8_J3k4_sigma0.5_rollout_centred_return
