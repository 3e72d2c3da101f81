# Trains checkpoints/8x8_sigma0.2_diffuser_value; see checkpoints/README.md
base: configs/base/train.yaml
model:
  gat: {heads: 4, layers: 2}
train: {model: diffuser_value, data: datasets/8x8_sigma0.2_20k.h5, out: checkpoints/8x8_sigma0.2_diffuser_value}
