# Trains checkpoints/8x8_sigma0.0625_travel_distance; see checkpoints/README.md
base: configs/base/train.yaml
train:
  model: distance
  data: datasets/8x8_sigma0.0625_eig_travel.h5
  out: checkpoints/8x8_sigma0.0625_travel_distance
  steps: 1500
