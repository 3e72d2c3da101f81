# The return model of 1x16 sigma 0.0625 trained on the travel-aware EIG's episodes (configs/data/1x16_sigma0.0625_eig_travel.yaml),
# with the budget and architecture of configs/train/1x16_sigma0.0625_return.yaml.
# Only the keys below differ from the base config. One command: cdas train --config configs/train/1x16_sigma0.0625_travel_return.yaml
base: configs/train/1x16_sigma0.0625_return.yaml
train:
  data: datasets/1x16_sigma0.0625_eig_travel.h5
  out: checkpoints/1x16_sigma0.0625_travel_return
