# Trains checkpoints/1x16_sigma0.0625_travel_trajectory; see checkpoints/README.md
base: configs/base/train.yaml
windows: {horizon: 8}
model:
  return_arch: unet
  gat: {heads: 4, layers: 2}
train:
  model: trajectory
  data: datasets/1x16_sigma0.0625_eig_travel.h5
  out: checkpoints/1x16_sigma0.0625_travel_trajectory
  steps: 3000
