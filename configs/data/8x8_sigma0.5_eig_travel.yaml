base: configs/base/data.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.5}
targets: {k: 1}
team: {agents: 1}
eig: {form: bernoulli, travel_weight: 0.02, travel_form: bernoulli}
data: {episodes: 20000, steps: 32, out: datasets/8x8_sigma0.5_eig_travel.h5, policy: eig_travel}
