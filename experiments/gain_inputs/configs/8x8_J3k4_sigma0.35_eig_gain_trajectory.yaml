# rho with the per-action gain maps as inputs, on the shipped J3 k4 sigma 0.35 data (bernoulli EIG) and budget.
base: configs/train/8x8_J3k4_sigma0.35_trajectory.yaml
model: {state: belief_position_gain}
train: {out: runs/gain_inputs/8x8_J3k4_sigma0.35_eig_gain_trajectory}
