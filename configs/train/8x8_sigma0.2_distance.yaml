# Trains checkpoints/8x8_sigma0.2_distance; see checkpoints/README.md
base: configs/base/train.yaml
train: {model: distance, data: datasets/8x8_sigma0.2_20k.h5, out: checkpoints/8x8_sigma0.2_distance, steps: 1500}
