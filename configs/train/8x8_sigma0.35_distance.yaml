# Trains checkpoints/8x8_sigma0.35_distance; see checkpoints/README.md
base: configs/base/train.yaml
train: {model: distance, data: datasets/8x8_sigma0.35.h5, out: checkpoints/8x8_sigma0.35_distance, steps: 1500}
