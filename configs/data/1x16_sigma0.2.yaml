# EIG episodes with reward labels for training on 1x16, sigma = 0.2 (J = 1, k = 1 as in the paper).
base: configs/base/data.yaml
grid: {rows: 1, cols: 16}
sensing: {sigma: 0.2}
targets: {k: 1}
team: {agents: 1}
data: {episodes: 5000, out: datasets/1x16_sigma0.2.h5, policy: eig}
windows: {horizon: 8}
