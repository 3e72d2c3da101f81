# 8x8 grid, sigma = 0.35, k = 1 target(s), J = 1 agent(s), sensing time c_s = 50 s.
seed: 0
threads: 0  # 0 = all cores
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.35, fov_depth: 3}
targets: {k: 1}
team: {agents: 1, p_drop: 0.0, delay_s: 0.0}
cost: {speed_mps: 1.0, cell_size_m: 1.0, sensing_s: 50}
recovery: {rule: probability}
cast: {depth: 2, rollouts: 25000, root: uniform}  # the paper's CAST settings
planner:  # D-AS / CD-AS: models trained on this setting's own episodes (configs/train/8x8_sigma0.35_*.yaml)
  trajectory: checkpoints/8x8_sigma0.35_trajectory
  return: checkpoints/8x8_sigma0.35_return
  distance: checkpoints/8x8_sigma0.35_distance
  samples: 100
  steps: 32
  alpha: 10.0  # chosen on tuning trials (seed 1, 50 trials): alpha 3 / 10 gave 7.18 / 5.88 censored measurements
  lambda: 0.02  # cdas only: ranking traded per metre of travel; a metre (1 s) is a fiftieth of a measurement (50 s), as in the team c_s = 50 configs
  guidance: posterior
  # D-AS samples with 8 steps (stop 31): within one paired SE of 32 on tuning trials with this ranker (seed 1, 50: -0.38 +- 0.63 measurements)
  das: {steps: 8, return_weight: 0, gain_weight: 1, gain_discount: 0.5}  # D-AS ranks its plans by their discounted information gain, chosen on tuning trials (seed 1, 50: 5.24 against 5.88 with nu). Algorithm 1: --set planner.das.return_weight=1 --set planner.das.gain_weight=0 --set planner.das.steps=0
  cdas: {steps: 8, return_weight: 0, gain_weight: 1, gain_discount: 0.5}  # CD-AS ranks by D-AS's discounted gain less lambda * travel, chosen on tuning trials (seed 1, 100: 274.5 s against 427.1 s with nu - 0.1 * travel, -152.6 ± 39.4; EIG 365.6); 8 steps within one paired SE of 32 there with nu (-0.22 ± 0.80 measurements, +0.6 ± 1.5 s)
eval:
  trials: 100  # test trials (seed 0); choices were made on seed 1
  max_measurements: 40
  policies: [das, cdas, eig, eig_bernoulli, ts, cast, random]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/8x8_sigma0.35_cs50
