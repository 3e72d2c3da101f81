# Episodes of the search-improved teacher
base: configs/base/data.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.35}
targets: {k: 4}
team: {agents: 3}
eig: {form: bernoulli}
rollout: {horizon: 40, draws: targets}
data:
  episodes: 10000
  steps: 64
  out: datasets/8x8_J3k4_sigma0.35_eig_rollout.h5
  policy: eig_rollout
