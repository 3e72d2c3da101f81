# The trajectory model of 1x16 sigma 0.0625 trained on the travel-aware EIG's episodes (configs/data/1x16_sigma0.0625_eig_travel.yaml),
# with the budget and architecture of configs/train/1x16_sigma0.0625_trajectory.yaml.
# Only the keys below differ from the base config. One command: cdas train --config configs/train/1x16_sigma0.0625_travel_trajectory.yaml
base: configs/train/1x16_sigma0.0625_trajectory.yaml
threads: 1
train:
  data: datasets/1x16_sigma0.0625_eig_travel.h5
  out: checkpoints/1x16_sigma0.0625_travel_trajectory
