# The listwise loss at temperature 0.25 on the shipped search-value nu's 8,000 episodes
# (configs/train/8x8_J3k4_sigma0.35_gain_rollout_return.yaml, otherwise unchanged).
base: configs/train/8x8_J3k4_sigma0.35_gain_rollout_return.yaml
train:
  return_loss: listwise
  rank_temperature: 0.25
  out: runs/search_values/listwise/8x8_J3k4_sigma0.35_centred8_8k_listwise_t0.25_return
