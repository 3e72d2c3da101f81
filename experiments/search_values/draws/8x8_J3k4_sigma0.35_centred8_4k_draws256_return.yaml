# As the 64-draw control, each target from 256 belief draws instead of 64 (a quarter of the noise
# variance of each rollout value).
base: experiments/search_values/draws/8x8_J3k4_sigma0.35_centred8_4k_draws64_return.yaml
train:
  target_samples: 256
  out: runs/search_values/draws/8x8_J3k4_sigma0.35_centred8_4k_draws256_return
