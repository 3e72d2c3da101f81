# The shipped J3 k4 sigma 0.35 search-value nu's recipe (centred rollout values of eight first
# actions per window, squared error) on the first 4,000 episodes of the eig_rollout data: the
# control for the listwise loss.
base: configs/train/8x8_J3k4_sigma0.35_gain_rollout_return.yaml
train:
  target_episodes: 4000
  out: runs/search_values/listwise/8x8_J3k4_sigma0.35_centred8_4k_mse_return
