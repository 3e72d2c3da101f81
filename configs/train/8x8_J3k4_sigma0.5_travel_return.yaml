# The return model of 8x8 J3 k4 sigma 0.5 trained on the travel-aware EIG's episodes (configs/data/8x8_J3k4_sigma0.5_eig_travel.yaml),
# with the budget and architecture of configs/train/8x8_J3k4_sigma0.5_return.yaml (beyond the paper).
# Only the keys below differ from the base config. One command: cdas train --config configs/train/8x8_J3k4_sigma0.5_travel_return.yaml
base: configs/train/8x8_J3k4_sigma0.5_return.yaml
train:
  data: datasets/8x8_J3k4_sigma0.5_eig_travel.h5
  out: checkpoints/8x8_J3k4_sigma0.5_travel_return
