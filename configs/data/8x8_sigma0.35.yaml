# 20,000 observation-aware (bernoulli) EIG episodes on 8x8, sigma = 0.35 (J = 1, k = 1)
base: configs/base/data.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.35}
targets: {k: 1}
team: {agents: 1}
eig: {form: bernoulli}
data: {episodes: 20000, steps: 32, out: datasets/8x8_sigma0.35.h5, policy: eig}
