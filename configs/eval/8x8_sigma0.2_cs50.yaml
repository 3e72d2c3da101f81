# 8x8 grid, sigma = 0.2, k = 1 target(s), J = 1 agent(s), sensing time c_s = 50 s.
base: configs/base/eval.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.2}
targets: {k: 1}
team: {agents: 1}
cost: {sensing_s: 50.0}
planner:
  trajectory: checkpoints/8x8_sigma0.2_trajectory
  return: checkpoints/8x8_sigma0.2_return
  distance: checkpoints/8x8_sigma0.2_distance
  das: {return_weight: -1.0}  # ranker and steps chosen on tuning trials (docs/experiments/shipped_planners.md)
  cdas: {steps: 8}  # chosen on tuning trials (docs/experiments/shipped_planners.md)
eval:
  max_measurements: 30
  policies: [das, cdas, eig, eig_bernoulli, ts, cast, random]
  out_dir: runs/eval/8x8_sigma0.2_cs50
