# Roll-in round 1, 8x8 J = 3, k = 4, sigma = 0.35 (DAgger-style): each agent's D-AS with round 0's trajectory model
# (checkpoints/8x8_J3k4_sigma0.35_trajectory) acts while fewer than m team measurements are complete (m uniform in
# [0, 16]), then the teacher team (observation-aware EIG) takes over, and only the teacher's 64 measurements are
# recorded: the teacher's actions in the states the planners reach. D-AS runs its fast setting (N = 32 plans,
# 4 sampling steps) on scenarios of a fresh data seed (4).
# experiments/improvement_rounds/configs/8x8_J3k4_sigma0.35_rollin1_trajectory.yaml fine-tunes rho on them.
# The whole round: experiments/improvement_rounds/improvement_round.sh 8x8_J3k4_sigma0.35 1 rollin
base: configs/base/data.yaml
seed: 4
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.35}
targets: {k: 4}
team: {agents: 3}
eig: {form: bernoulli}
data:
  episodes: 2000
  steps: 64
  out: datasets/8x8_J3k4_sigma0.35_rollin1.h5
  policy: eig
  rollin_policy: das
  rollin_steps: 16
planner:
  trajectory: checkpoints/8x8_J3k4_sigma0.35_trajectory
  return: checkpoints/8x8_J3k4_sigma0.35_return
  samples: 32
  steps: 4
  alpha: 3.0  # round 0's choice on tuning trials
