base: configs/base/eval.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.0625}
targets: {k: 4}
team: {agents: 3, p_drop: 0.5, delay_s: 5.0}
cost: {sensing_s: 0.0}
ts: {cut: absolute}  # chosen on tuning trials: the relative cut misses targets here (docs/experiments/ts_cut.md)
planner:
  trajectory: checkpoints/8x8_J3k4_sigma0.0625_trajectory
  return: checkpoints/8x8_J3k4_sigma0.0625_return
  distance: checkpoints/8x8_J3k4_sigma0.0625_distance
  das: {steps: 8, gain_weight: 1.0}  # D-AS ranks its plans by their information gain
  cdas: {steps: 8}  # chosen on tuning trials (docs/experiments/shipped_planners.md)
eval:
  max_measurements: 40
  policies: [das, cdas, eig, eig_bernoulli, ts, cast, random]
  out_dir: runs/eval/8x8_J3k4_sigma0.0625_lossy
