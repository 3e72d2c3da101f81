# DAgger round 2, 8x8 sigma = 0.35: D-AS with DAgger round 1's trajectory model (checkpoints/8x8_sigma0.35_trajectory_dagger1)
# acts for the first m measurements (m uniform in [0, 8]) on scenarios of a fresh data seed (5), then the teacher
# (observation-aware EIG), whose 32 measurements alone are recorded. The round aggregates them with the data round 1
# trained on (experiments/improvement_rounds/configs/8x8_sigma0.35_dagger2_trajectory.yaml). The whole round: experiments/improvement_rounds/improvement_round.sh 8x8_sigma0.35 2 dagger
seed: 5
threads: 0
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.35, fov_depth: 3}
targets: {k: 1}
team: {agents: 1}
recovery: {rule: probability}
eig: {form: bernoulli}
planner:
  trajectory: checkpoints/8x8_sigma0.35_trajectory_dagger1
  return: checkpoints/8x8_sigma0.35_return
  samples: 32
  steps: 4
  alpha: 10.0  # round 0's choice on tuning trials
  guidance: posterior
data:
  episodes: 2000
  steps: 32
  label_samples: 64
  policy: eig
  rollin_policy: das
  rollin_steps: 8
  out: datasets/8x8_sigma0.35_dagger2_rollin.h5
label: {sampler: bernoulli}
windows: {horizon: 10, gamma: 0.99, val_fraction: 0.1}
