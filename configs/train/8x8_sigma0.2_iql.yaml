# Shipped checkpoint checkpoints/8x8_sigma0.2_iql (IQL: twin Q, V, softmax actor) trained on configs/data/8x8_sigma0.2_20k.yaml.
# Reproduce: cdas generate --config configs/data/8x8_sigma0.2_20k.yaml && cdas train --config configs/train/8x8_sigma0.2_iql.yaml
# The official constants (expectile 0.7, beta 3, weights capped at 100, polyak 0.005, Adam 3e-4,
# cosine decay on the actor only, no gradient clipping); smaller MLPs (128, 128) than its (256, 256).
seed: 1
threads: 1
device: cpu
windows: {horizon: 2, gamma: 0.99, val_fraction: 0.1}
iql: {hidden: [128, 128], expectile: 0.7, temperature: 3.0, max_weight: 100.0, polyak: 0.005}
train:
  model: iql
  data: datasets/8x8_sigma0.2_20k.h5
  out: checkpoints/8x8_sigma0.2_iql
  steps: 10000
  batch: 256
  lr: 3.0e-4
  weight_decay: 0.0
  warmup: 0
  lr_min_ratio: 0.0
  grad_clip: 0.0
  ema_decay: 0.0
  log_every: 200
  val_every: 1000
  val_windows: 4096
  checkpoint_every: 2500
