# Trains checkpoints/8x8_sigma0.5_gain_trajectory (rho reading the per-action gain maps); see checkpoints/README.md
base: configs/train/8x8_sigma0.5_trajectory.yaml
model: {state: belief_position_gain}
train: {out: checkpoints/8x8_sigma0.5_gain_trajectory}
