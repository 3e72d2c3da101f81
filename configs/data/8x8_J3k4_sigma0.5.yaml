base: configs/base/data.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.5}
targets: {k: 4}
team: {agents: 3}
eig: {form: bernoulli}
data: {episodes: 10000, steps: 64, out: datasets/8x8_J3k4_sigma0.5.h5, policy: eig}
