# 5,000 three-agent Gaussian-EIG episodes with four targets on 16x16, sigma = 0.2; 96 team steps give each agent 32 actions, so about 22 windows of H = 10 along each agent's own actions.
# 5000 episodes x 96 team measurements. One command: cdas generate --config configs/data/16x16_J3k4_sigma0.2.yaml
seed: 1
threads: 0
grid: {rows: 16, cols: 16}
sensing: {sigma: 0.2, fov_depth: 3}
targets: {k: 4}
team: {agents: 3}
recovery: {rule: probability}
eig: {form: gaussian}
data:
  episodes: 5000
  steps: 96
  label_samples: 64
  policy: eig
  out: datasets/16x16_J3k4_sigma0.2.h5
label: {sampler: bernoulli}
windows: {horizon: 10, gamma: 0.99, val_fraction: 0.1}
