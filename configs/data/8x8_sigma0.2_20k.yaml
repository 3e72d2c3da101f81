# 20,000 Gaussian-EIG episodes with reward labels on 8x8, sigma = 0.2 (J = 1, k = 1), for rho, nu and d of this setting.
# 20000 episodes x 32 team measurements. One command: cdas generate --config configs/data/8x8_sigma0.2_20k.yaml
seed: 1
threads: 0
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.2, fov_depth: 3}
targets: {k: 1}
team: {agents: 1}
recovery: {rule: probability}
eig: {form: gaussian}
data:
  episodes: 20000
  steps: 32
  label_samples: 64
  policy: eig
  out: datasets/8x8_sigma0.2_20k.h5
label: {sampler: bernoulli}
windows: {horizon: 10, gamma: 0.99, val_fraction: 0.1}
