# As 8x8_J3k4_sigma0.35_rollout_return.yaml, with each window's values centred on their mean over
# its four first actions.
base: experiments/search_values/configs/8x8_J3k4_sigma0.35_rollout_return.yaml
train:
  target_centre: true
  out: runs/search_values/8x8_J3k4_sigma0.35_rollout_centred_return
