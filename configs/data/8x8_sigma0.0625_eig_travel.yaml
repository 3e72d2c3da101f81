# 20,000 episodes of the travel-aware greedy EIG (eig_travel, travel_weight 0.3 nats per second of travel) on 8x8,
# sigma = 0.0625 (J = 1, k = 1), for CD-AS models whose proposals travel as little as their teacher. The weight is the
# largest whose measurements stayed within one paired SE of EIG's on tuning trials (seed 1, 100: 0.1 / 0.2 / 0.3 / 0.5
# gave -0.24 / -0.08 / +0.20 / +0.43 ± 0.21-0.26 measurements and 3.7 / 3.1 / 2.6 / 2.3 s against EIG's 8.1 s).
# Only the keys below differ from the base config. One command: cdas generate --config configs/data/8x8_sigma0.0625_eig_travel.yaml
base: configs/data/8x8_sigma0.0625.yaml
eig: {form: gaussian, travel_weight: 0.3}
data:
  episodes: 20000
  policy: eig_travel
  out: datasets/8x8_sigma0.0625_eig_travel.h5
