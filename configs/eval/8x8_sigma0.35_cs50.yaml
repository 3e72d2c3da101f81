# 8x8 grid, sigma = 0.35, k = 1 target(s), J = 1 agent(s), sensing time c_s = 50 s.
base: configs/base/eval.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.35}
targets: {k: 1}
team: {agents: 1}
cost: {sensing_s: 50.0}
planner:
  trajectory: checkpoints/8x8_sigma0.35_trajectory
  return: checkpoints/8x8_sigma0.35_return
  distance: checkpoints/8x8_sigma0.35_distance
  alpha: 10.0  # chosen on tuning trials (seed 1, 50 trials): alpha 3 / 10 gave 7.18 / 5.88 censored measurements
  lambda: 0.02
  das: {steps: 8, gain_weight: 1.0, gain_discount: 0.5}  # D-AS ranks its plans by their discounted information gain, chosen on tuning trials (seed 1, 50
  cdas: {steps: 8, return_weight: 0.0, gain_weight: 1.0, gain_discount: 0.5}  # CD-AS ranks by D-AS's discounted gain less lambda * travel, chosen on tuning trials (seed 1, 100
eval:
  max_measurements: 40
  policies: [das, cdas, eig, eig_bernoulli, ts, cast, random]
  out_dir: runs/eval/8x8_sigma0.35_cs50
