# Trains checkpoints/16x16_J3k4_sigma0.0625_distance; see checkpoints/README.md
base: configs/base/train.yaml
model:
  gat: {radius: 3}  # local attention: 25 cells per node instead of 256
train:
  model: distance
  data: datasets/16x16_J3k4_sigma0.0625.h5
  out: checkpoints/16x16_J3k4_sigma0.0625_distance
  steps: 1500
