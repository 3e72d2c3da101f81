# nu with the per-action gain maps as node features, on eig_rollout's J3 k4 sigma 0.35 episodes.
base: configs/train/8x8_J3k4_sigma0.35_return.yaml
model: {state: belief_position_gain}
train:
  data: datasets/8x8_J3k4_sigma0.35_eig_rollout.h5
  out: runs/gain_inputs/8x8_J3k4_sigma0.35_gain_return
