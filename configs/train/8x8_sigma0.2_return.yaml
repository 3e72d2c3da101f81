# Trains checkpoints/8x8_sigma0.2_return; see checkpoints/README.md
base: configs/base/train.yaml
train: {model: return, data: datasets/8x8_sigma0.2_20k.h5, out: checkpoints/8x8_sigma0.2_return}
