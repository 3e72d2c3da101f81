# 16x16 grid, sigma = 0.0625, k = 4 target(s), J = 3 agent(s), sensing time c_s = 0 s.
base: configs/base/eval.yaml
grid: {rows: 16, cols: 16}
sensing: {sigma: 0.0625}
targets: {k: 4}
team: {agents: 3}
cost: {sensing_s: 0.0}
ts: {cut: absolute}  # chosen on tuning trials: the relative cut misses targets here (docs/experiments/ts_cut.md)
planner:
  trajectory: checkpoints/16x16_J3k4_sigma0.0625_trajectory
  return: checkpoints/16x16_J3k4_sigma0.0625_return
  distance: checkpoints/16x16_J3k4_sigma0.0625_distance
  steps: 8  # 32 steps would take about 40 min per planner for 50 trials here
  das: {gain_weight: 1.0}  # D-AS ranks its plans by their information gain, chosen on tuning trials (seed 1, 20 trials
eval:
  trials: 50  # test trials (seed 0); choices were made on seed 1
  max_measurements: 120
  policies: [das, cdas, eig, eig_bernoulli, ts, cast, random]
  out_dir: runs/eval/16x16_J3k4_sigma0.0625
