# Trains checkpoints/8x8_sigma0.2_diffusion_policy; see checkpoints/README.md
base: configs/base/train.yaml
model:
  gat: {heads: 4, layers: 2}
diffusion: {steps: 100, prediction: epsilon}
train:
  model: trajectory
  data: datasets/8x8_sigma0.2_20k.h5
  out: checkpoints/8x8_sigma0.2_diffusion_policy
  steps: 8000
  lr: 1e-04
  weight_decay: 1e-06
  warmup: 500
  lr_min_ratio: 0.0
  grad_clip: 0.0
  ema_decay: 0.9999
  ema_power: 0.75
  beta1: 0.95
  log_every: 100
  val_every: 500
  checkpoint_every: 1000
