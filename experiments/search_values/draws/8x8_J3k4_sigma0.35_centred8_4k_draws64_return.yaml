# The shipped J3 k4 sigma 0.35 search-value nu's recipe (centred rollout values of eight first
# actions per window) on the file's first 4,000 episodes: the control for the 256-draw targets.
base: configs/train/8x8_J3k4_sigma0.35_gain_rollout_return.yaml
train:
  target_episodes: 4000
  out: runs/search_values/draws/8x8_J3k4_sigma0.35_centred8_4k_draws64_return
