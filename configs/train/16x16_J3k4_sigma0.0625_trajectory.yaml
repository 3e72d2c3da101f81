# Trains checkpoints/16x16_J3k4_sigma0.0625_trajectory; see checkpoints/README.md
base: configs/base/train.yaml
model:
  gat: {radius: 3}  # local attention: 25 cells per node instead of 256
train:
  model: trajectory
  data: datasets/16x16_J3k4_sigma0.0625.h5
  out: checkpoints/16x16_J3k4_sigma0.0625_trajectory
  steps: 4000  # half the 8x8 budget: a 16x16 step costs 4x (about 22 min on one core)
