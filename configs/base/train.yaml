# What every training config shares; a model file sets what differs.
seed: 1
threads: 1
windows: {horizon: 10}
model:
  unet: {width: 16, time_dim: 16, state_dim: 32}
  gat: {heads: 2, layers: 1}
train: {batch: 128}
