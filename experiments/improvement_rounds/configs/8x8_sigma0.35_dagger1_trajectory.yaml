# DAgger round 1, 8x8 sigma = 0.35: fine-tunes round 0's rho (checkpoints/8x8_sigma0.35_trajectory) on the aggregate of
# round 0's 20,000 teacher episodes (configs/data/8x8_sigma0.35.yaml) and the 2000 teacher episodes recorded after a D-AS
# roll-in (experiments/improvement_rounds/configs/8x8_sigma0.35_rollin1_data.yaml): 2000 steps at a third of round 0's learning rate.
# The whole round: experiments/improvement_rounds/improvement_round.sh 8x8_sigma0.35 1 dagger
seed: 1
threads: 1
device: cpu
windows: {horizon: 10, gamma: 0.99, val_fraction: 0.1}
diffusion: {steps: 64, schedule: cosine, clip: true}
model:
  return_arch: gat
  unet: {width: 16, multipliers: [1, 2], time_dim: 16, state_dim: 32, groups: 8}
  gat: {dim: 32, heads: 2, layers: 1}
train:
  model: trajectory
  data: datasets/8x8_sigma0.35_dagger1.h5
  out: checkpoints/8x8_sigma0.35_trajectory_dagger1
  steps: 2000
  batch: 128
  lr: 3.0e-4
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
  init: checkpoints/8x8_sigma0.35_trajectory  # fine-tune round 0's weights
