# Trains checkpoints/8x8_sigma0.5_travel_position_trajectory; see checkpoints/README.md
base: configs/base/train.yaml
model:
  state: belief_position  # the belief, and the acting agent's cell one-hot
train:
  model: trajectory
  data: datasets/8x8_sigma0.5_eig_travel.h5
  out: checkpoints/8x8_sigma0.5_travel_position_trajectory
  steps: 8000
