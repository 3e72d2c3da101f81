# 1x16 grid, sigma = 0.0625, k = 1 target(s), J = 1 agent(s), sensing time c_s = 0 s
base: configs/base/eval.yaml
grid: {rows: 1, cols: 16}
sensing: {sigma: 0.0625}
targets: {k: 1}
team: {agents: 1}
cost: {sensing_s: 0.0}
eig: {travel_weight: 0.05}
cast: {rollouts: 5000}
planner:
  trajectory: checkpoints/1x16_sigma0.0625_travel_trajectory
  return: checkpoints/1x16_sigma0.0625_travel_return
  distance: checkpoints/1x16_sigma0.0625_travel_distance
  samples: 1000
  steps: 16
  alpha: 10.0  # chosen on tuning trials (docs/results.md § Tuning trials)
  lambda: 3.0
  das: {return_weight: -1.0}  # ranker and steps chosen on tuning trials (docs/experiments/shipped_planners.md)
eval: {trials: 200, max_measurements: 12, policies: [cdas, das, eig, eig_travel, cast], out_dir: runs/eval/1x16_sigma0.0625_travel}
