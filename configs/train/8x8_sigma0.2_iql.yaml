# Trains checkpoints/8x8_sigma0.2_iql (iql); its data: configs/data/, see checkpoints/README.md
base: configs/base/train.yaml
windows: {horizon: 2}
model:
  unet: {width: 32, time_dim: 32, state_dim: 64}
  gat: {heads: 4, layers: 2}
train:
  model: iql
  data: datasets/8x8_sigma0.2_20k.h5
  out: checkpoints/8x8_sigma0.2_iql
  steps: 10000
  batch: 256
  lr: 3e-04
  weight_decay: 0.0
  warmup: 0
  lr_min_ratio: 0.0
  grad_clip: 0.0
  ema_decay: 0.0
  log_every: 200
  val_every: 1000
  val_windows: 4096
  checkpoint_every: 2500
iql: {hidden: [128, 128]}
