# 8x8 grid, sigma = 0.2, k = 1 target(s), J = 1 agent(s), sensing time c_s = 50 s.
seed: 0
threads: 0  # 0 = all cores
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.2, fov_depth: 3}
targets: {k: 1}
team: {agents: 1, p_drop: 0.0, delay_s: 0.0}
cost: {speed_mps: 1.0, cell_size_m: 1.0, sensing_s: 50}
recovery: {rule: probability}
cast: {depth: 2, rollouts: 25000, root: uniform}  # the paper's CAST settings
planner:  # D-AS / CD-AS: models trained on this setting's own episodes (configs/train/8x8_sigma0.2_*.yaml)
  trajectory: checkpoints/8x8_sigma0.2_trajectory
  return: checkpoints/8x8_sigma0.2_return
  distance: checkpoints/8x8_sigma0.2_distance
  samples: 100
  steps: 32  # not 8: D-AS at 8 steps was +0.60 ± 0.29 censored measurements on tuning trials (seed 1, 100; docs/bigger_areas.md)
  alpha: 3.0  # chosen on tuning trials (seed 1, 50 trials): alpha 3 / 10 / 30 gave 3.28 / 4.02 / 3.94 censored measurements
  lambda: 0.1  # cdas only: return traded per metre of travel
  # CD-AS keeps Algorithm 1's nu - 0.1 * travel at c_s = 50 (stop 33): tuning trials (seed 1, 100) read it level with the plan gain - 0.02 * travel (-8.9 ± 15.2 s for the gain), fresh ones (seed 2, 100) +25.6 ± 19.0 s for the gain
  guidance: posterior
  cdas: {steps: 8}  # CD-AS alone: 8 steps within one paired SE of 32 on tuning trials (seed 1, 100: -0.15 ± 0.34 measurements, +0.0 ± 0.4 s)
eval:
  trials: 100  # test trials (seed 0); choices were made on seed 1
  max_measurements: 30
  policies: [das, cdas, eig, eig_bernoulli, ts, cast, random]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/8x8_sigma0.2_cs50
