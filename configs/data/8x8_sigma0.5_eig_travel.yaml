# 20,000 episodes of the travel-aware greedy EIG (eig_travel, bernoulli gain, travel_weight 0.02 nats per second of travel)
# on 8x8, sigma = 0.5 (J = 1, k = 1), for CD-AS models whose proposals travel as little as their teacher. The weight is
# eig_travel's in configs/eval/8x8_sigma0.5.yaml (chosen on tuning trials in stop 34, docs/results.md).
# One command: cdas generate --config configs/data/8x8_sigma0.5_eig_travel.yaml
seed: 1
threads: 0
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.5, fov_depth: 3}
targets: {k: 1}
team: {agents: 1}
recovery: {rule: probability}
eig: {form: bernoulli, travel_weight: 0.02, travel_form: bernoulli}
data:
  episodes: 20000
  steps: 32
  label_samples: 64
  policy: eig_travel
  out: datasets/8x8_sigma0.5_eig_travel.h5
label: {sampler: bernoulli}
windows: {horizon: 10, gamma: 0.99, val_fraction: 0.1}
