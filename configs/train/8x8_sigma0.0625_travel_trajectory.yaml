# Trains checkpoints/8x8_sigma0.0625_travel_trajectory; see checkpoints/README.md
base: configs/base/train.yaml
model:
  gat: {heads: 4, layers: 2}
train:
  model: trajectory
  data: datasets/8x8_sigma0.0625_eig_travel.h5
  out: checkpoints/8x8_sigma0.0625_travel_trajectory
  steps: 16000
