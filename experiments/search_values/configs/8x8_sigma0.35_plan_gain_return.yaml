# nu regressed onto the discounted information gain of each plan (the teacher's and three with a
# highest-EIG first action in its place) under the window's belief.
base: configs/train/8x8_sigma0.35_gain_return.yaml
train:
  return_target: plan_gain
  target_alternatives: 3
  target_episodes: 4000
  out: runs/search_values/8x8_sigma0.35_plan_gain_return
