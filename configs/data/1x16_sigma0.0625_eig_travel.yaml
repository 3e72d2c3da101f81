# 5000 episodes of the travel-aware greedy EIG (eig_travel, travel_weight 0.05 nats per second of travel) on 1x16,
# sigma = 0.0625 (J = 1, k = 1), for CD-AS models whose proposals travel as little as their teacher. The weight is
# configs/eval/1x16_sigma0.0625.yaml's eig_travel weight: the largest whose measurements stayed within one paired SE of
# EIG's on tuning trials (seed 1, 200). One command: cdas generate --config configs/data/1x16_sigma0.0625_eig_travel.yaml
seed: 1
threads: 0
grid: {rows: 1, cols: 16}
sensing: {sigma: 0.0625, fov_depth: 3}
targets: {k: 1}
team: {agents: 1}
recovery: {rule: probability}
eig: {form: gaussian, travel_weight: 0.05}
data:
  episodes: 5000
  steps: 16
  label_samples: 64
  policy: eig_travel
  out: datasets/1x16_sigma0.0625_eig_travel.h5
label: {sampler: bernoulli}
windows: {horizon: 8, gamma: 0.99, val_fraction: 0.1}
