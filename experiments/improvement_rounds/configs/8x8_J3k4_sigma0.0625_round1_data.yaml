# Improvement round 1, 8x8 J = 3, k = 4, sigma = 1/16: D-AS with the round-0 trajectory model (checkpoints/8x8_J3k4_sigma0.0625_trajectory)
# generates its own episodes on scenarios of a fresh data seed (2), with the planner's fast setting
# (N = 32 plans, 4 sampling steps). `cdas select` keeps those that recovered no later than EIG on the same
# scenario and appends 2000 of the teacher's episodes, and experiments/improvement_rounds/configs/8x8_J3k4_sigma0.0625_round1_trajectory.yaml
# fine-tunes rho on them. The whole round: experiments/improvement_rounds/improvement_round.sh 8x8_J3k4_sigma0.0625 1
base: configs/base/data.yaml
seed: 2
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.0625}
targets: {k: 4}
team: {agents: 3}
data: {episodes: 600, steps: 64, out: datasets/8x8_J3k4_sigma0.0625_round1.h5, policy: das}
planner:
  trajectory: checkpoints/8x8_J3k4_sigma0.0625_trajectory
  return: checkpoints/8x8_J3k4_sigma0.0625_return
  samples: 32
  steps: 4
  alpha: 3.0  # round 0's choice on tuning trials
