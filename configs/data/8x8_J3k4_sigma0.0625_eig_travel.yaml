# 10,000 episodes of the travel-aware greedy EIG (eig_travel, travel_weight 0.3 nats per second of travel) on 8x8,
# sigma = 0.0625, J = 3 agents, k = 4 targets, for CD-AS models whose proposals travel as little as their teacher. The
# weight is eig_travel's in configs/eval/8x8_J3k4_sigma0.0625.yaml (chosen on tuning trials in stop 34, docs/results.md).
# Only the keys below differ from the base config. One command: cdas generate --config configs/data/8x8_J3k4_sigma0.0625_eig_travel.yaml
base: configs/data/8x8_J3k4_sigma0.0625.yaml
eig: {form: gaussian, travel_weight: 0.3}
data:
  policy: eig_travel
  out: datasets/8x8_J3k4_sigma0.0625_eig_travel.h5
