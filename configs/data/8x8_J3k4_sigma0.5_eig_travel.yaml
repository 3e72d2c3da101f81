# 10,000 episodes of the travel-aware greedy EIG (eig_travel, bernoulli gain, travel_weight 0.01 nats per second of
# travel) on 8x8, sigma = 0.5, J = 3 agents, k = 4 targets, for CD-AS models whose proposals travel as little as their
# teacher. The weight is eig_travel's in configs/eval/8x8_J3k4_sigma0.5.yaml (chosen on tuning trials in stop 34).
# Only the keys below differ from the base config. One command: cdas generate --config configs/data/8x8_J3k4_sigma0.5_eig_travel.yaml
base: configs/data/8x8_J3k4_sigma0.5.yaml
eig: {form: bernoulli, travel_weight: 0.01, travel_form: bernoulli}
data:
  policy: eig_travel
  out: datasets/8x8_J3k4_sigma0.5_eig_travel.h5
