# 1x16 grid, sigma = 0.0625, k = 1 target(s), J = 1 agent(s), sensing time c_s = 0 s.
base: configs/base/eval.yaml
grid: {rows: 1, cols: 16}
sensing: {sigma: 0.0625}
targets: {k: 1}
team: {agents: 1}
cost: {sensing_s: 0.0}
eig: {travel_weight: 0.05}
cast: {rollouts: 5000}  # the paper's CAST settings
ts: {cut: absolute}  # chosen on tuning trials (docs/experiments/ts_cut.md)
planner:
  trajectory: checkpoints/1x16_sigma0.0625_trajectory
  return: checkpoints/1x16_sigma0.0625_return
  distance: checkpoints/1x16_sigma0.0625_distance
  samples: 1000  # every N from 100 to 10,000 is within about one SE in 1x16 (README sweep)
  steps: 16
  alpha: 10.0  # chosen on tuning trials (seed 1, 200 trials)
  das: {return_weight: -1.0}  # ranker and steps chosen on tuning trials (docs/experiments/shipped_planners.md)
eval:
  trials: 200  # test trials (seed 0); choices were made on seed 1
  max_measurements: 12  # good policies recover by T = 6-7; keeps `make demo` short
  policies: [das, cdas, eig, eig_bernoulli, eig_travel, ts, cast, random]
  out_dir: runs/eval/1x16_sigma0.0625
