# DAgger round 1, 8x8 sigma = 0.35: the same episodes as experiments/improvement_rounds/configs/8x8_sigma0.35_rollin1_data.yaml (the same seed
# and round-0 models): D-AS acts for the first m measurements (m uniform in [0, 8]), then the teacher (observation-aware
# EIG), whose 32 measurements alone are recorded. The round aggregates them with the data round 0 trained on
# (experiments/improvement_rounds/configs/8x8_sigma0.35_dagger1_trajectory.yaml). The whole round: experiments/improvement_rounds/improvement_round.sh 8x8_sigma0.35 1 dagger
base: configs/base/data.yaml
seed: 4
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.35}
targets: {k: 1}
team: {agents: 1}
eig: {form: bernoulli}
data:
  episodes: 2000
  steps: 32
  out: datasets/8x8_sigma0.35_rollin1.h5
  policy: eig
  rollin_policy: das
  rollin_steps: 8
planner: {trajectory: checkpoints/8x8_sigma0.35_trajectory, return: checkpoints/8x8_sigma0.35_return, samples: 32, steps: 4}
