# 16x16 grid, sigma = 0.0625, k = 4 target(s), J = 3 agent(s), sensing time c_s = 0 s.
seed: 0
threads: 0  # 0 = all cores
grid: {rows: 16, cols: 16}
sensing: {sigma: 0.0625, fov_depth: 3}
targets: {k: 4}
team: {agents: 3, p_drop: 0.0, delay_s: 0.0}
cost: {speed_mps: 1.0, cell_size_m: 1.0, sensing_s: 0}
recovery: {rule: probability}
cast: {depth: 2, rollouts: 25000, root: uniform}  # the paper's CAST settings
planner:  # D-AS / CD-AS: models trained on this setting's own episodes (configs/train/16x16_J3k4_sigma0.0625_*.yaml)
  trajectory: checkpoints/16x16_J3k4_sigma0.0625_trajectory
  return: checkpoints/16x16_J3k4_sigma0.0625_return
  distance: checkpoints/16x16_J3k4_sigma0.0625_distance
  samples: 100
  steps: 8  # 32 steps would take about 40 min per planner for 50 trials here; few-step study: docs/bigger_areas.md
  alpha: 3.0  # the 8x8 J = 3, k = 4 choice (tuning trials, seed 1); not re-tuned on 16x16
  lambda: 0.1  # cdas only: return traded per metre of travel
  das: {return_weight: 0, gain_weight: 1}  # D-AS ranks its plans by their information gain, chosen on tuning trials (seed 1, 20 trials: 29.85 against 40.85 with nu); CD-AS keeps nu - lambda * travel
  guidance: posterior
eval:
  trials: 50  # test trials (seed 0); choices were made on seed 1
  max_measurements: 120
  policies: [das, cdas, eig, eig_bernoulli, ts, cast, random]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/16x16_J3k4_sigma0.0625
