# 5000 episodes of the travel-aware greedy EIG (eig_travel, travel_weight 0.05 nats per second of travel) on 1x16,
# sigma = 0.0625 (J = 1, k = 1), for CD-AS models whose proposals travel as little as their teacher. The weight is
# configs/eval/1x16_sigma0.0625.yaml's eig_travel weight: the largest whose measurements stayed within one paired SE of
# EIG's on tuning trials (seed 1, 200).
# Only the keys below differ from the base config. One command: cdas generate --config configs/data/1x16_sigma0.0625_eig_travel.yaml
base: configs/data/1x16_sigma0.0625.yaml
eig: {form: gaussian, travel_weight: 0.05}
data:
  policy: eig_travel
  out: datasets/1x16_sigma0.0625_eig_travel.h5
