# 8x8 grid, sigma = 0.0625, k = 4 target(s), J = 3 agent(s), sensing time c_s = 0 s.
base: configs/base/eval.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.0625}
targets: {k: 4}
team: {agents: 3}
cost: {sensing_s: 0.0}
eig: {travel_weight: 0.3}
rollout: {samples: 256, horizon: 40, draws: targets}  # the rollout ranker of D-AS (and eig_rollout)
ts: {cut: absolute}  # chosen on tuning trials: the relative cut misses targets here (docs/experiments/ts_cut.md)
planner:
  trajectory: checkpoints/8x8_J3k4_sigma0.0625_trajectory
  return: checkpoints/8x8_J3k4_sigma0.0625_return
  distance: checkpoints/8x8_J3k4_sigma0.0625_distance
  das: {steps: 8, rollout_weight: 1.0}  # ranker and steps chosen on tuning trials (docs/experiments/shipped_planners.md)
  cdas: {steps: 8}  # chosen on tuning trials (docs/experiments/shipped_planners.md)
eval:
  max_measurements: 40
  policies: [das, cdas, eig, eig_bernoulli, eig_travel, ts, cast, random]
  out_dir: runs/eval/8x8_J3k4_sigma0.0625
