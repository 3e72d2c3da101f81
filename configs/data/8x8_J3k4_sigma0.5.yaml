# 10,000 three-agent observation-aware (bernoulli) EIG episodes with four targets on 8x8, sigma = 0.5: at this noise the Gaussian EIG ignores what it sees (DESIGN.md, Evaluation protocol), so the better greedy team is the one to learn from. 64 team steps give each agent about 21 actions.
# 10000 episodes x 64 team measurements. One command: cdas generate --config configs/data/8x8_J3k4_sigma0.5.yaml
seed: 1
threads: 0
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.5, fov_depth: 3}
targets: {k: 4}
team: {agents: 3}
recovery: {rule: probability}
eig: {form: bernoulli}
data:
  episodes: 10000
  steps: 64
  label_samples: 64
  policy: eig
  out: datasets/8x8_J3k4_sigma0.5.h5
label: {sampler: bernoulli}
windows: {horizon: 10, gamma: 0.99, val_fraction: 0.1}
