# EIG episodes with reward labels for training on 8x8, sigma = 0.2 (J = 1, k = 1 as in the paper).
base: configs/base/data.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.2}
targets: {k: 1}
team: {agents: 1}
data: {episodes: 5000, steps: 32, out: datasets/8x8_sigma0.2.h5, policy: eig}
