# Improvement round 1, 8x8 sigma = 0.35: D-AS with the round-0 trajectory model (checkpoints/8x8_sigma0.35_trajectory)
# generates its own episodes on scenarios of a fresh data seed (2), with the planner's fast setting
# (N = 32 plans, 4 sampling steps). `cdas select` keeps those that recovered no later than EIG on the same
# scenario and appends 2000 of the teacher's episodes, and experiments/improvement_rounds/configs/8x8_sigma0.35_round1_trajectory.yaml
# fine-tunes rho on them. The whole round: experiments/improvement_rounds/improvement_round.sh 8x8_sigma0.35 1
base: configs/base/data.yaml
seed: 2
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.35}
targets: {k: 1}
team: {agents: 1}
eig: {form: bernoulli}
data: {episodes: 1200, steps: 32, out: datasets/8x8_sigma0.35_round1.h5, policy: das}
planner: {trajectory: checkpoints/8x8_sigma0.35_trajectory, return: checkpoints/8x8_sigma0.35_return, samples: 32, steps: 4}
