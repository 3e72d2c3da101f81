# 8x8 grid, sigma = 0.5, k = 4 target(s), J = 3 agent(s), sensing time c_s = 50 s: one look does not decide.
seed: 0
threads: 0  # 0 = all cores
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.5, fov_depth: 3}
targets: {k: 4}
team: {agents: 3, p_drop: 0.0, delay_s: 0.0}
cost: {speed_mps: 1.0, cell_size_m: 1.0, sensing_s: 50}
recovery: {rule: probability}
cast: {depth: 2, rollouts: 25000, root: uniform}  # the paper's CAST settings
rollout: {draws: targets, samples: 256, horizon: 40, candidates: 16}  # eig_rollout: chosen on tuning trials (seed 1) of 8x8 sigma 0.35 (docs/results.md)
planner:  # D-AS / CD-AS: models trained on this setting's own episodes (configs/train/8x8_J3k4_sigma0.5_*.yaml)
  trajectory: checkpoints/8x8_J3k4_sigma0.5_trajectory
  return: checkpoints/8x8_J3k4_sigma0.5_return
  distance: checkpoints/8x8_J3k4_sigma0.5_distance
  samples: 100
  steps: 32
  alpha: 3.0  # the c_s = 0 config's choice on tuning trials (seed 1, 50 trials): alpha 3 / 10 gave 26.64 / 27.44 censored team measurements (EIG 27.50)
  lambda: 0.02  # cdas only: score traded per metre of travel; a metre (1 s) is a fiftieth of a measurement (50 s), as in the other c_s = 50 team configs
  guidance: posterior
  # D-AS ranks its plans by the rollout value of their first action (the rollout section), beyond the paper: the J3 k4
  # sigma 0.35 choice, its horizon (40 against 80) chosen on this setting's tuning trials (docs/results.md § The shipped D-AS). CD-AS keeps nu - lambda * travel.
  # Algorithm 1 (the paper's nu ranking): --set planner.das.return_weight=1 --set planner.das.rollout_weight=0 --set planner.das.steps=0
  # D-AS samples with 8 steps (stop 31): within one paired SE of 32 on tuning trials with this ranker (seed 1, 40: +0.33 +- 1.16 team measurements)
  das: {steps: 8, return_weight: 0, rollout_weight: 1}
  cdas: {steps: 8, return_weight: 0, rollout_weight: 1}  # the c_s = 0 config's 8 steps (its tuning trials, seed 1, 40: +0.68 ± 2.43 team measurements against 32)
  # CD-AS ranks its plans by the rollout value of their first action less 0.02 * travel, beyond the paper, chosen on tuning
  # trials (seed 1, 40): 934 s against 1094 s for the discounted gain (gamma 0.5) and 1352 s for nu - 0.1 * travel
  # (-418 ± 104 s, paired). Algorithm 1 for CD-AS: --set planner.cdas.return_weight=1 --set planner.cdas.rollout_weight=0 --set planner.lambda=0.1
eval:
  trials: 100  # test trials (seed 0); choices were made on seed 1
  max_measurements: 80
  policies: [das, cdas, eig, eig_bernoulli, ts, cast]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/8x8_J3k4_sigma0.5_cs50
