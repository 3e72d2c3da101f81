# 8x8 grid, sigma = 0.35, k = 4 target(s), J = 3 agent(s), sensing time c_s = 0 s: one look does not decide.
seed: 0
threads: 0  # 0 = all cores
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.35, fov_depth: 3}
targets: {k: 4}
team: {agents: 3, p_drop: 0.0, delay_s: 0.0}
cost: {speed_mps: 1.0, cell_size_m: 1.0, sensing_s: 0}
recovery: {rule: probability}
cast: {depth: 2, rollouts: 25000, root: uniform}  # the paper's CAST settings
rollout: {draws: targets, samples: 256, horizon: 40, candidates: 16}  # eig_rollout: chosen on tuning trials (seed 1) of 8x8 sigma 0.35 (docs/results.md)
planner:  # D-AS / CD-AS: models trained on this setting's own episodes (configs/train/8x8_J3k4_sigma0.35_*.yaml)
  trajectory: checkpoints/8x8_J3k4_sigma0.35_trajectory
  return: checkpoints/8x8_J3k4_sigma0.35_return
  distance: checkpoints/8x8_J3k4_sigma0.35_distance
  samples: 100
  steps: 32
  alpha: 3.0  # chosen on tuning trials (seed 1, 50 trials): alpha 3 / 10 gave 14.82 / 15.34 censored team measurements (EIG 14.76)
  lambda: 0.1  # cdas only: return traded per metre of travel
  guidance: posterior
  # D-AS ranks its plans by the rollout value of their first action (the rollout section), beyond the paper: chosen on
  # tuning trials (seed 1, 40: level with the gain ranker, 10.75 / 10.80) and on fresh ones (seed 2, 100: 10.85 against
  # 12.17), docs/results.md § D-AS by ranker. CD-AS keeps nu - lambda * travel. Algorithm 1 (the paper's nu ranking):
  # --set planner.das.return_weight=1 --set planner.das.rollout_weight=0 --set planner.das.steps=0
  # D-AS samples with 8 steps (stop 31): within one paired SE of 32 on tuning trials with this ranker (seed 1, 40: +0.07 +- 0.79 team measurements)
  das: {steps: 8, return_weight: 0, rollout_weight: 1}
  cdas: {steps: 16}  # CD-AS samples with 16 steps (stop 32): within one paired SE of 32 on tuning trials (seed 1, 40: -0.20 ± 1.41 team measurements, +0.8 ± 2.8 s; 8 steps read +1.73 ± 1.57, beyond); 32: --set planner.cdas.steps=0
eval:
  trials: 100  # test trials (seed 0); choices were made on seed 1
  max_measurements: 60
  policies: [das, cdas, eig, eig_bernoulli, eig_rollout, ts, cast, random]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/8x8_J3k4_sigma0.35
