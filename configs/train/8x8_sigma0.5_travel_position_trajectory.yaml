# The trajectory model of 8x8 sigma 0.5 trained on the travel-aware EIG's episodes (configs/data/8x8_sigma0.5_eig_travel.yaml), with the agent's cell as a third state channel (model.state: belief_position),
# with the budget and architecture of configs/train/8x8_sigma0.5_trajectory.yaml (beyond the paper).
# One command: cdas train --config configs/train/8x8_sigma0.5_travel_position_trajectory.yaml
seed: 1
threads: 1
device: cpu
windows: {horizon: 10, gamma: 0.99, val_fraction: 0.1}
diffusion: {steps: 64, schedule: cosine, clip: true}
model:
  state: belief_position  # the belief, and the acting agent's cell one-hot
  return_arch: gat
  unet: {width: 16, multipliers: [1, 2], time_dim: 16, state_dim: 32, groups: 8}
  gat: {dim: 32, heads: 2, layers: 1}
train:
  model: trajectory
  data: datasets/8x8_sigma0.5_eig_travel.h5
  out: checkpoints/8x8_sigma0.5_travel_position_trajectory
  steps: 8000
  batch: 128
  lr: 1.0e-3
  weight_decay: 1.0e-4
  warmup: 100
  lr_min_ratio: 0.05
  grad_clip: 1.0
  ema_decay: 0.995
  log_every: 50
  val_every: 250
  val_windows: 2048
  checkpoint_every: 500
  noise_return: false
