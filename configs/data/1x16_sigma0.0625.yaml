# EIG episodes with reward labels for training on 1x16, sigma = 0.0625 (J = 1, k = 1 as in the paper).
# 5000 episodes x 16 steps: 45000 windows of H = 8. One command: cdas generate --config configs/data/1x16_sigma0.0625.yaml
seed: 1
threads: 0
grid: {rows: 1, cols: 16}
sensing: {sigma: 0.0625, fov_depth: 3}
targets: {k: 1}
team: {agents: 1}
recovery: {rule: probability}
eig: {form: gaussian}
data:
  episodes: 5000
  steps: 16
  label_samples: 64
  policy: eig
  out: datasets/1x16_sigma0.0625.h5
label: {sampler: bernoulli}
windows: {horizon: 8, gamma: 0.99, val_fraction: 0.1}
