# The trajectory model of 8x8 J3 k4 sigma 0.5 trained on the travel-aware EIG's episodes (configs/data/8x8_J3k4_sigma0.5_eig_travel.yaml), with the acting agent's cell as a third state channel (model.state: belief_position),
# with the budget and architecture of configs/train/8x8_J3k4_sigma0.5_trajectory.yaml (beyond the paper).
# Only the keys below differ from the base config. One command: cdas train --config configs/train/8x8_J3k4_sigma0.5_travel_position_trajectory.yaml
base: configs/train/8x8_J3k4_sigma0.5_trajectory.yaml
model:
  state: belief_position  # the belief, and the acting agent's cell one-hot
train:
  data: datasets/8x8_J3k4_sigma0.5_eig_travel.h5
  out: checkpoints/8x8_J3k4_sigma0.5_travel_position_trajectory
