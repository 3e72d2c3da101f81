# Trains checkpoints/8x8_J3k4_sigma0.35_eig_rollout_gain_trajectory (rho reading the per-action gain
# maps, on eig_rollout's episodes); see checkpoints/README.md
base: configs/train/8x8_J3k4_sigma0.35_trajectory.yaml
model: {state: belief_position_gain}
train:
  data: datasets/8x8_J3k4_sigma0.35_eig_rollout.h5
  out: checkpoints/8x8_J3k4_sigma0.35_eig_rollout_gain_trajectory
