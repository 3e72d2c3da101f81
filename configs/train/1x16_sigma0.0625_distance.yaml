# Trains checkpoints/1x16_sigma0.0625_distance; see checkpoints/README.md
base: configs/base/train.yaml
windows: {horizon: 8}
train: {model: distance, data: datasets/1x16_sigma0.0625.h5, out: checkpoints/1x16_sigma0.0625_distance, steps: 6000}
