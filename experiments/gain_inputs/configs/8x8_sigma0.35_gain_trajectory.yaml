# rho with the per-action gain maps as inputs, on the shipped 8x8 sigma 0.35 data and budget.
base: configs/train/8x8_sigma0.35_trajectory.yaml
model: {state: belief_position_gain}
train: {out: runs/gain_inputs/8x8_sigma0.35_gain_trajectory}
