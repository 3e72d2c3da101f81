# 5,000 three-agent Gaussian-EIG episodes with four targets on 16x16, sigma = 1/16
base: configs/base/data.yaml
grid: {rows: 16, cols: 16}
sensing: {sigma: 0.0625}
targets: {k: 4}
team: {agents: 3}
data: {episodes: 5000, steps: 96, out: datasets/16x16_J3k4_sigma0.0625.h5, policy: eig}
