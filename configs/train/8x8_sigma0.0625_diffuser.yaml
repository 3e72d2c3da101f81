# Trains checkpoints/8x8_sigma0.0625_diffuser; see checkpoints/README.md
base: configs/base/train.yaml
threads: 0
model:
  gat: {heads: 4, layers: 2}
train: {model: diffuser, data: datasets/8x8_sigma0.0625.h5, out: checkpoints/8x8_sigma0.0625_diffuser, steps: 3000}
