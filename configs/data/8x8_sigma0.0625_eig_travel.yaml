base: configs/base/data.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.0625}
targets: {k: 1}
team: {agents: 1}
eig: {travel_weight: 0.3}
data: {episodes: 20000, steps: 32, out: datasets/8x8_sigma0.0625_eig_travel.h5, policy: eig_travel}
