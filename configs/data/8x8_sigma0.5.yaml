# 20,000 observation-aware (bernoulli) EIG episodes on 8x8, sigma = 0.5 (J = 1, k = 1): at this noise the Gaussian EIG ignores what it sees (DESIGN.md, Evaluation protocol), so the better greedy agent is the one to learn from.
# 20000 episodes x 32 team measurements. One command: cdas generate --config configs/data/8x8_sigma0.5.yaml
seed: 1
threads: 0
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.5, fov_depth: 3}
targets: {k: 1}
team: {agents: 1}
recovery: {rule: probability}
eig: {form: bernoulli}
data:
  episodes: 20000
  steps: 32
  label_samples: 64
  policy: eig
  out: datasets/8x8_sigma0.5.h5
label: {sampler: bernoulli}
windows: {horizon: 10, gamma: 0.99, val_fraction: 0.1}
