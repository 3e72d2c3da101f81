# 10,000 three-agent Gaussian-EIG episodes with four targets on 8x8, sigma = 1/16
base: configs/base/data.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.0625}
targets: {k: 4}
team: {agents: 3}
data: {episodes: 10000, steps: 64, out: datasets/8x8_J3k4_sigma0.0625.h5, policy: eig}
