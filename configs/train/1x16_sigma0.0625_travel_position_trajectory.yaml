# The trajectory model of 1x16 sigma 0.0625 trained on the travel-aware EIG's episodes (configs/data/1x16_sigma0.0625_eig_travel.yaml)
# with the agent's cell as a third state channel (model.state: belief_position), beyond the paper; otherwise the data, budget
# and architecture of configs/train/1x16_sigma0.0625_travel_trajectory.yaml.
# Only the keys below differ from the base config. One command: cdas train --config configs/train/1x16_sigma0.0625_travel_position_trajectory.yaml
base: configs/train/1x16_sigma0.0625_trajectory.yaml
threads: 1
model:
  state: belief_position  # the belief, and the acting agent's cell one-hot
train:
  data: datasets/1x16_sigma0.0625_eig_travel.h5
  out: checkpoints/1x16_sigma0.0625_travel_position_trajectory
