# rho on the eig_rollout episodes, with the budget of the shipped J3 k4 sigma 0.35 rho.
base: configs/train/8x8_J3k4_sigma0.35_trajectory.yaml
train:
  data: datasets/8x8_J3k4_sigma0.35_eig_rollout.h5
  out: runs/lookahead/8x8_J3k4_sigma0.35_eig_rollout_trajectory
