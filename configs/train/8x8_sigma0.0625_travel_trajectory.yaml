# The trajectory model of 8x8 sigma 0.0625 trained on the travel-aware EIG's episodes (configs/data/8x8_sigma0.0625_eig_travel.yaml),
# with the budget and architecture of configs/train/8x8_sigma0.0625_trajectory.yaml.
# Only the keys below differ from the base config. One command: cdas train --config configs/train/8x8_sigma0.0625_travel_trajectory.yaml
base: configs/train/8x8_sigma0.0625_trajectory.yaml
train:
  data: datasets/8x8_sigma0.0625_eig_travel.h5
  out: checkpoints/8x8_sigma0.0625_travel_trajectory
