# 20,000 episodes of the travel-aware greedy EIG (eig_travel, travel_weight 0.3 nats per second of travel) on 8x8,
# sigma = 0.0625 (J = 1, k = 1), for CD-AS models whose proposals travel as little as their teacher. The weight is the
# largest whose measurements stayed within one paired SE of EIG's on tuning trials (seed 1, 100: 0.1 / 0.2 / 0.3 / 0.5
# gave -0.24 / -0.08 / +0.20 / +0.43 ± 0.21-0.26 measurements and 3.7 / 3.1 / 2.6 / 2.3 s against EIG's 8.1 s).
# One command: cdas generate --config configs/data/8x8_sigma0.0625_eig_travel.yaml
seed: 1
threads: 0
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.0625, fov_depth: 3}
targets: {k: 1}
team: {agents: 1}
recovery: {rule: probability}
eig: {form: gaussian, travel_weight: 0.3}
data:
  episodes: 20000
  steps: 32
  label_samples: 64
  policy: eig_travel
  out: datasets/8x8_sigma0.0625_eig_travel.h5
label: {sampler: bernoulli}
windows: {horizon: 10, gamma: 0.99, val_fraction: 0.1}
