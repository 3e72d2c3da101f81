# 8x8 grid, sigma = 0.35, k = 4 target(s), J = 3 agent(s), sensing time c_s = 50 s: one look does not decide.
seed: 0
threads: 0  # 0 = all cores
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.35, fov_depth: 3}
targets: {k: 4}
team: {agents: 3, p_drop: 0.0, delay_s: 0.0}
cost: {speed_mps: 1.0, cell_size_m: 1.0, sensing_s: 50}
recovery: {rule: probability}
cast: {depth: 2, rollouts: 25000, root: uniform}  # the paper's CAST settings
rollout: {draws: targets, samples: 256, horizon: 40, candidates: 16}  # eig_rollout: chosen on tuning trials (seed 1) of 8x8 sigma 0.35 (docs/results.md)
planner:  # D-AS / CD-AS: models trained on this setting's own episodes (configs/train/8x8_J3k4_sigma0.35_*.yaml)
  trajectory: checkpoints/8x8_J3k4_sigma0.35_trajectory
  return: checkpoints/8x8_J3k4_sigma0.35_return
  distance: checkpoints/8x8_J3k4_sigma0.35_distance
  samples: 100
  steps: 32
  alpha: 3.0  # the c_s = 0 config's choice on tuning trials (seed 1, 50 trials): alpha 3 / 10 gave 14.82 / 15.34 censored team measurements (EIG 14.76)
  lambda: 0.02  # cdas only: score traded per metre of travel; a metre (1 s) is a fiftieth of a measurement (50 s), as in the other c_s = 50 team configs
  guidance: posterior
  # D-AS ranks its plans by the rollout value of their first action (the rollout section), beyond the paper: chosen on
  # tuning trials (seed 1, 40: level with the gain ranker, 10.75 / 10.80) and on fresh ones (seed 2, 100: 10.85 against
  # 12.17), docs/results.md § D-AS by ranker. CD-AS keeps nu - lambda * travel. Algorithm 1 (the paper's nu ranking):
  # --set planner.das.return_weight=1 --set planner.das.rollout_weight=0 --set planner.das.steps=0
  # D-AS samples with 8 steps (stop 31): within one paired SE of 32 on tuning trials with this ranker (seed 1, 40: +0.07 +- 0.79 team measurements)
  das: {steps: 8, return_weight: 0, rollout_weight: 1}
  cdas: {steps: 16, return_weight: 0, rollout_weight: 1}  # the c_s = 0 config's 16 steps (its tuning trials, seed 1, 40: -0.20 ± 1.41 team measurements against 32)
  # CD-AS ranks its plans by the rollout value of their first action less 0.02 * travel, beyond the paper, chosen on tuning
  # trials (seed 1, 40): 598 s against 711 s for the discounted gain (gamma 0.5) and 800 s for nu - 0.1 * travel
  # (-201 ± 80 s, paired). Algorithm 1 for CD-AS: --set planner.cdas.return_weight=1 --set planner.cdas.rollout_weight=0 --set planner.lambda=0.1
eval:
  trials: 100  # test trials (seed 0); choices were made on seed 1
  max_measurements: 60
  policies: [das, cdas, eig, eig_bernoulli, ts, cast]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/8x8_J3k4_sigma0.35_cs50
