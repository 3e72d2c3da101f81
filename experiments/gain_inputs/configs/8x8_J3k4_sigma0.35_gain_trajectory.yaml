# rho with the per-action gain maps as inputs, on eig_rollout's J3 k4 sigma 0.35 episodes (the
# search-improved teacher), with the budget of the shipped rho.
base: configs/train/8x8_J3k4_sigma0.35_trajectory.yaml
model: {state: belief_position_gain}
train:
  data: datasets/8x8_J3k4_sigma0.35_eig_rollout.h5
  out: runs/gain_inputs/8x8_J3k4_sigma0.35_gain_trajectory
