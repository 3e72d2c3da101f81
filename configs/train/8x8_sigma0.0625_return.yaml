# Trains checkpoints/8x8_sigma0.0625_return; see checkpoints/README.md
base: configs/base/train.yaml
threads: 0
train: {model: return, data: datasets/8x8_sigma0.0625.h5, out: checkpoints/8x8_sigma0.0625_return}
