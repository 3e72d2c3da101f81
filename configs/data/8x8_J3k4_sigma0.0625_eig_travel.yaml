base: configs/base/data.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.0625}
targets: {k: 4}
team: {agents: 3}
eig: {travel_weight: 0.3}
data:
  episodes: 10000
  steps: 64
  out: datasets/8x8_J3k4_sigma0.0625_eig_travel.h5
  policy: eig_travel
