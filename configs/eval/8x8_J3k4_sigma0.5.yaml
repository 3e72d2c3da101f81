# 8x8 grid, sigma = 0.5, k = 4 target(s), J = 3 agent(s), sensing time c_s = 0 s: one look does not decide.
seed: 0
threads: 0  # 0 = all cores
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.5, fov_depth: 3}
targets: {k: 4}
team: {agents: 3, p_drop: 0.0, delay_s: 0.0}
cost: {speed_mps: 1.0, cell_size_m: 1.0, sensing_s: 0}
recovery: {rule: probability}
eig: {travel_form: bernoulli, travel_weight: 0.01}  # eig_travel: the largest weight whose measurements stayed within one paired SE of the greedy EIG it extends, on tuning trials (seed 1, 100: 0.005 / 0.01 / 0.02 read +0.03 / +0.26 / +4.48 ± 1.09-1.83 team measurements against eig_bernoulli and 34.2 / 29.4 / 24.7 s, eig_bernoulli 53.7 s)
cast: {depth: 2, rollouts: 25000, root: uniform}  # the paper's CAST settings
rollout: {draws: targets, samples: 256, horizon: 40, candidates: 16}  # eig_rollout: chosen on tuning trials (seed 1) of 8x8 sigma 0.35 (docs/results.md)
planner:  # D-AS / CD-AS: models trained on this setting's own episodes (configs/train/8x8_J3k4_sigma0.5_*.yaml)
  trajectory: checkpoints/8x8_J3k4_sigma0.5_trajectory
  return: checkpoints/8x8_J3k4_sigma0.5_return
  distance: checkpoints/8x8_J3k4_sigma0.5_distance
  samples: 100
  steps: 32
  alpha: 3.0  # chosen on tuning trials (seed 1, 50 trials): alpha 3 / 10 gave 26.64 / 27.44 censored team measurements (EIG 27.50)
  lambda: 0.1  # cdas only: return traded per metre of travel
  guidance: posterior
  # D-AS ranks its plans by the rollout value of their first action (the rollout section), beyond the paper: the J3 k4
  # sigma 0.35 choice, its horizon (40 against 80) chosen on this setting's tuning trials (docs/results.md § The shipped D-AS). CD-AS keeps nu - lambda * travel.
  # Algorithm 1 (the paper's nu ranking): --set planner.das.return_weight=1 --set planner.das.rollout_weight=0 --set planner.das.steps=0
  # D-AS samples with 8 steps (stop 31): within one paired SE of 32 on tuning trials with this ranker (seed 1, 40: +0.33 +- 1.16 team measurements)
  das: {steps: 8, return_weight: 0, rollout_weight: 1}
  cdas: {steps: 8}  # CD-AS samples with 8 steps (stop 32): within one paired SE of 32 on tuning trials (seed 1, 40: +0.68 ± 2.43 team measurements, +4.0 ± 4.3 s); 32: --set planner.cdas.steps=0
eval:
  trials: 100  # test trials (seed 0); choices were made on seed 1
  max_measurements: 80
  policies: [das, cdas, eig, eig_bernoulli, eig_travel, eig_rollout, ts, cast, random]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/8x8_J3k4_sigma0.5
