# Trains checkpoints/8x8_J3k4_sigma0.5_travel_return; see checkpoints/README.md
base: configs/base/train.yaml
train:
  model: return
  data: datasets/8x8_J3k4_sigma0.5_eig_travel.h5
  out: checkpoints/8x8_J3k4_sigma0.5_travel_return
