# Roll-in round 2, 8x8 sigma = 0.35 (DAgger-style): D-AS with roll-in round 1's trajectory model (checkpoints/8x8_sigma0.35_trajectory_rollin1)
# acts for the first m measurements of each episode (m uniform in [0, 8]), then the teacher (observation-aware EIG)
# takes over, and only the teacher's 32 measurements are recorded: the teacher's actions in the states the planner
# reaches. D-AS runs its fast setting (N = 32 plans, 4 sampling steps) on scenarios of a fresh data seed (5).
# experiments/improvement_rounds/configs/8x8_sigma0.35_rollin2_trajectory.yaml fine-tunes rho on them.
# The whole round: experiments/improvement_rounds/improvement_round.sh 8x8_sigma0.35 2 rollin
seed: 5
threads: 0
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.35, fov_depth: 3}
targets: {k: 1}
team: {agents: 1}
recovery: {rule: probability}
eig: {form: bernoulli}
planner:
  trajectory: checkpoints/8x8_sigma0.35_trajectory_rollin1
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
  out: datasets/8x8_sigma0.35_rollin2.h5
label: {sampler: bernoulli}
windows: {horizon: 10, gamma: 0.99, val_fraction: 0.1}
