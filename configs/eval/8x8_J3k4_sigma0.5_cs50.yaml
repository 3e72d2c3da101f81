# 8x8 grid, sigma = 0.5, k = 4 target(s), J = 3 agent(s), sensing time c_s = 50 s
base: configs/base/eval.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.5}
targets: {k: 4}
team: {agents: 3}
cost: {sensing_s: 50.0}
rollout: {samples: 256, horizon: 40, draws: targets}  # eig_rollout: chosen on tuning trials (seed 1) of 8x8 sigma 0.35 (docs/results.md)
planner:
  trajectory: checkpoints/8x8_J3k4_sigma0.5_trajectory
  return: checkpoints/8x8_J3k4_sigma0.5_return
  distance: checkpoints/8x8_J3k4_sigma0.5_distance
  lambda: 0.02
  das: {steps: 8, rollout_weight: 1.0}  # ranker and steps chosen on tuning trials (docs/experiments/shipped_planners.md)
  cdas: {steps: 8, return_weight: 0.0, rollout_weight: 1.0}  # the c_s = 0 config's 8 steps (its tuning trials, seed 1, 40
eval:
  max_measurements: 80
  policies: [das, cdas, eig, eig_bernoulli, ts, cast]
  out_dir: runs/eval/8x8_J3k4_sigma0.5_cs50
