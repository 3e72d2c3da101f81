# 1x16 grid, sigma = 0.2, k = 1 target(s), J = 1 agent(s), sensing time c_s = 50 s.
seed: 0
threads: 0  # 0 = all cores
grid: {rows: 1, cols: 16}
sensing: {sigma: 0.2, fov_depth: 3}
targets: {k: 1}
team: {agents: 1, p_drop: 0.0, delay_s: 0.0}
cost: {speed_mps: 1.0, cell_size_m: 1.0, sensing_s: 50}
recovery: {rule: probability}
cast: {depth: 2, rollouts: 5000, root: uniform}  # the paper's CAST settings
planner:  # D-AS / CD-AS: shipped checkpoints of this setting
  trajectory: checkpoints/1x16_sigma0.2_trajectory
  return: checkpoints/1x16_sigma0.2_return
  distance: checkpoints/1x16_sigma0.2_distance
  samples: 1000  # every N from 100 to 10,000 is within about one SE in 1x16 (README sweep); 100 with 16 steps is the fast one
  steps: 16
  alpha: 3.0  # chosen on tuning trials (seed 1, 200 trials): alpha 3 / 10 gave 3.15 / 3.60 censored measurements (EIG 3.25)
  lambda: 0.1  # cdas only: return traded per metre of travel
  # CD-AS keeps Algorithm 1's nu - 0.1 * travel at c_s = 50 (stop 33): tuning trials (seed 1, 200) read it level with the plan gain - 0.02 * travel (+2.0 ± 8.7 s for the gain), fresh ones (seed 2, 200) +18.3 ± 8.7 s for the gain
  guidance: posterior
eval:
  trials: 200  # test trials (seed 0); choices were made on seed 1
  max_measurements: 30
  policies: [cdas, das, eig, eig_bernoulli, cast]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/1x16_sigma0.2_cs50
