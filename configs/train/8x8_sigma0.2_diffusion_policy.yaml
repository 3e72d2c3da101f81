# Shipped checkpoint checkpoints/8x8_sigma0.2_diffusion_policy (Diffusion Policy: plan denoiser, noise prediction) trained on configs/data/8x8_sigma0.2_20k.yaml.
# Reproduce: cdas generate --config configs/data/8x8_sigma0.2_20k.yaml && cdas train --config configs/train/8x8_sigma0.2_diffusion_policy.yaml
# Chi et al.'s recipe: 100-step DDPM with the squared-cosine schedule, epsilon prediction, clipped
# x0, AdamW 1e-4 (betas 0.95, 0.999, weight decay 1e-6), 500 warm-up steps then cosine, EMA with
# power 0.75 (at most 0.9999), no gradient clipping; the U-Net of rho (width 16), H = 10.
seed: 1
threads: 1
device: cpu
windows: {horizon: 10, gamma: 0.99, val_fraction: 0.1}
diffusion: {steps: 100, schedule: cosine, clip: true, prediction: epsilon}
model:
  unet: {width: 16, multipliers: [1, 2], time_dim: 16, state_dim: 32, groups: 8}
train:
  model: trajectory
  data: datasets/8x8_sigma0.2_20k.h5
  out: checkpoints/8x8_sigma0.2_diffusion_policy
  steps: 8000
  batch: 128
  lr: 1.0e-4
  weight_decay: 1.0e-6
  beta1: 0.95
  beta2: 0.999
  warmup: 500
  lr_min_ratio: 0.0
  grad_clip: 0.0
  ema_decay: 0.9999
  ema_power: 0.75
  log_every: 100
  val_every: 500
  val_windows: 2048
  checkpoint_every: 1000
