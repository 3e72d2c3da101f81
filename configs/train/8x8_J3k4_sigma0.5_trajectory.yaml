# Trains checkpoints/8x8_J3k4_sigma0.5_trajectory; see checkpoints/README.md
base: configs/base/train.yaml
train:
  model: trajectory
  data: datasets/8x8_J3k4_sigma0.5.h5
  out: checkpoints/8x8_J3k4_sigma0.5_trajectory
  steps: 8000
