# EIG episodes with reward labels for training on 8x8, sigma = 0.2 (J = 1, k = 1 as in the paper).
# 5000 episodes x 32 steps: 115000 windows of H = 10. One command: cdas generate --config configs/data/8x8_sigma0.2.yaml
seed: 1
threads: 0
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.2, fov_depth: 3}
targets: {k: 1}
team: {agents: 1}
recovery: {rule: probability}
eig: {form: gaussian}
data:
  episodes: 5000
  steps: 32
  label_samples: 64
  policy: eig
  out: datasets/8x8_sigma0.2.h5
label: {sampler: bernoulli}
windows: {horizon: 10, gamma: 0.99, val_fraction: 0.1}
