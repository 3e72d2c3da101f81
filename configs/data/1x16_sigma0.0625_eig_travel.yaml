base: configs/base/data.yaml
grid: {rows: 1, cols: 16}
sensing: {sigma: 0.0625}
targets: {k: 1}
team: {agents: 1}
eig: {travel_weight: 0.05}
data: {episodes: 5000, out: datasets/1x16_sigma0.0625_eig_travel.h5, policy: eig_travel}
windows: {horizon: 8}
