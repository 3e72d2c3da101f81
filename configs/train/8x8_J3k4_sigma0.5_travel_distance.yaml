# The distance model of 8x8 J3 k4 sigma 0.5 trained on the travel-aware EIG's episodes (configs/data/8x8_J3k4_sigma0.5_eig_travel.yaml),
# with the budget and architecture of configs/train/8x8_J3k4_sigma0.5_distance.yaml (beyond the paper).
# Only the keys below differ from the base config. One command: cdas train --config configs/train/8x8_J3k4_sigma0.5_travel_distance.yaml
base: configs/train/8x8_J3k4_sigma0.5_distance.yaml
train:
  data: datasets/8x8_J3k4_sigma0.5_eig_travel.h5
  out: checkpoints/8x8_J3k4_sigma0.5_travel_distance
