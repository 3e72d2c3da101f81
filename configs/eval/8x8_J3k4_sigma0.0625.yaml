# 8x8 grid, sigma = 0.0625, k = 4 target(s), J = 3 agent(s), sensing time c_s = 0 s.
seed: 0
threads: 0  # 0 = all cores
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.0625, fov_depth: 3}
targets: {k: 4}
team: {agents: 3, p_drop: 0.0, delay_s: 0.0}
cost: {speed_mps: 1.0, cell_size_m: 1.0, sensing_s: 0}
recovery: {rule: probability}
eig: {travel_weight: 0.3}  # eig_travel: the largest weight whose measurements stayed within one paired SE of the greedy EIG it extends, on tuning trials (seed 1, 100: 0.1 / 0.2 / 0.3 / 0.5 read +0.45 / +0.29 / +0.37 / +1.80 ± 0.42-0.55 team measurements against eig and 11.1 / 9.5 / 8.1 / 4.5 s, eig 20.4 s)
cast: {depth: 2, rollouts: 25000, root: uniform}  # the paper's CAST settings
rollout: {draws: targets, samples: 256, horizon: 40, candidates: 16}  # the rollout ranker of D-AS (and eig_rollout): the sigma >= 0.35 configs' choice, the settings stop 29 ran here
planner:  # D-AS / CD-AS: models trained on this setting's own episodes (configs/train/8x8_J3k4_sigma0.0625_*.yaml)
  trajectory: checkpoints/8x8_J3k4_sigma0.0625_trajectory
  return: checkpoints/8x8_J3k4_sigma0.0625_return
  distance: checkpoints/8x8_J3k4_sigma0.0625_distance
  samples: 100
  steps: 32  # not 8: not chosen on tuning trials here; D-AS at 8 steps read +0.83 ± 0.45 on the test trials (docs/bigger_areas.md)
  alpha: 3.0  # chosen on tuning trials (seed 1, 50 trials): alpha 3 / 10 gave 8.02 / 8.22 censored team measurements (EIG 8.08)
  lambda: 0.1  # cdas only: return traded per metre of travel
  guidance: posterior
  # D-AS ranks its plans by the rollout value of their first action (the rollout section), beyond the paper: level with
  # the gain ranker on tuning trials (seed 1, 50: 7.80 against 7.26) and ahead on fresh ones (seed 2, 100: 7.81 against
  # 8.34, -0.53 +- 0.39), docs/results.md § The shipped D-AS. CD-AS keeps nu - lambda * travel.
  # Algorithm 1 (the paper's nu ranking): --set planner.das.return_weight=1 --set planner.das.rollout_weight=0 --set planner.das.steps=0
  # D-AS samples with 8 steps (stop 31): within one paired SE of 32 on tuning trials with this ranker (seed 1, 50: -0.04 +- 0.26 team measurements)
  das: {steps: 8, return_weight: 0, rollout_weight: 1}
  cdas: {steps: 8}  # CD-AS alone: 8 steps within one paired SE of 32 on tuning trials (seed 1, 100: -0.08 ± 0.48 measurements, +0.3 ± 0.8 s)
eval:
  trials: 100  # test trials (seed 0); choices were made on seed 1
  max_measurements: 40
  policies: [das, cdas, eig, eig_bernoulli, eig_travel, ts, cast, random]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/8x8_J3k4_sigma0.0625
