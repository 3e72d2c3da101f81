# Centred rollout values of eight first actions per window (the teacher's and seven highest-EIG
# alternatives), on the file's first 8,000 episodes, trained twice as long.
base: experiments/search_values/configs/8x8_J3k4_sigma0.35_rollout_return.yaml
train:
  target_centre: true
  target_alternatives: 7
  target_episodes: 8000
  steps: 4000
  out: runs/search_values/8x8_J3k4_sigma0.35_rollout_centred8_return
