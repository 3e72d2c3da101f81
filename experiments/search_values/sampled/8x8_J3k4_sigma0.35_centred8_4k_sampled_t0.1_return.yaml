# The shipped J3 k4 sigma 0.35 search-value nu's recipe (centred rollout values, squared error) on the
# first 4,000 eig_rollout episodes, with the 7 alternatives of each window drawn by EIG at
# temperature 0.1 instead of the highest-EIG ones.
base: configs/train/8x8_J3k4_sigma0.35_gain_rollout_return.yaml
train:
  target_episodes: 4000
  target_alternatives: 7
  target_alternatives_from: sampled
  target_alternative_temperature: 0.1
  out: runs/search_values/sampled/8x8_J3k4_sigma0.35_centred8_4k_sampled_t0.1_return
