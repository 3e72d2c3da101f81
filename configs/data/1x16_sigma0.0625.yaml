base: configs/base/data.yaml
grid: {rows: 1, cols: 16}
sensing: {sigma: 0.0625}
targets: {k: 1}
team: {agents: 1}
data: {episodes: 5000, out: datasets/1x16_sigma0.0625.h5, policy: eig}
windows: {horizon: 8}
