# 8x8 grid, sigma = 0.0625, k = 1 target(s), J = 1 agent(s), sensing time c_s = 0 s.
base: configs/base/eval.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.0625}
targets: {k: 1}
team: {agents: 1}
cost: {sensing_s: 0.0}
eig: {travel_weight: 0.3}
planner:
  trajectory: checkpoints/8x8_sigma0.0625_trajectory
  return: checkpoints/8x8_sigma0.0625_return
  distance: checkpoints/8x8_sigma0.0625_distance
  steps: 8  # chosen on tuning trials (seed 1
  das: {gain_weight: 1.0}  # D-AS ranks its plans by their information gain
eval:
  max_measurements: 40
  policies: [das, cdas, eig, eig_bernoulli, eig_travel, ts, cast, random]
  out_dir: runs/eval/8x8_sigma0.0625
