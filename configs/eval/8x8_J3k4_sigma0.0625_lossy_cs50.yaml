# 8x8 grid, sigma = 0.0625, k = 4, J = 3 agents on a lossy channel (p_drop 0.5, delay 5 s), c_s = 50 s.
seed: 0
threads: 0  # 0 = all cores
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.0625, fov_depth: 3}
targets: {k: 4}
team: {agents: 3, p_drop: 0.5, delay_s: 5.0}
cost: {speed_mps: 1.0, cell_size_m: 1.0, sensing_s: 50}
recovery: {rule: probability}
cast: {depth: 2, rollouts: 25000, root: uniform}  # the paper's CAST settings
planner:  # D-AS / CD-AS: models trained on this setting's own episodes (configs/train/8x8_J3k4_sigma0.0625_*.yaml)
  trajectory: checkpoints/8x8_J3k4_sigma0.0625_trajectory
  return: checkpoints/8x8_J3k4_sigma0.0625_return
  distance: checkpoints/8x8_J3k4_sigma0.0625_distance
  samples: 100
  steps: 32  # not 8 for nu (CD-AS and D-AS set their own below): not chosen on tuning trials here; D-AS at 8 steps read +0.83 ± 0.45 on the test trials (docs/bigger_areas.md)
  alpha: 3.0  # the J3 k4 sigma 1/16 choice (its tuning trials, seed 1, 50: alpha 3 / 10 gave 8.02 / 8.22, EIG 8.08); not re-tuned on the lossy team, where EIG reads 8.52 on the same seed
  lambda: 0.02  # cdas only: score traded per metre of travel; 0.02 with the gain ranker below (tuning trials, seed 1, 50)
  guidance: posterior
  # D-AS samples with 8 steps (stop 31): within one paired SE of 32 on tuning trials with this ranker (seed 1, 50: -0.06 +- 0.49 team measurements)
  das: {steps: 8, return_weight: 0, gain_weight: 1}  # D-AS ranks its plans by their information gain: the J3 k4 sigma 1/16 models' tuning choice over nu (seed 1, 50: 7.26 against 8.02), and over the rollout ranker on this team's tuning trials (seed 1, 50: 8.18 against 9.04); CD-AS keeps nu - lambda * travel. Algorithm 1: --set planner.das.return_weight=1 --set planner.das.gain_weight=0 --set planner.das.steps=0
  cdas: {steps: 8, return_weight: 0, gain_weight: 1}  # CD-AS alone: 8 steps within one paired SE of 32 on tuning trials (seed 1, 100: -0.08 ± 0.48 measurements, +0.3 ± 0.8 s)
  # CD-AS ranks its plans by gain - 0.02 * travel at c_s = 50, beyond the paper: on tuning trials (seed 1, 50) it cost
  # less than nu - 0.1 * travel in both teams (J3 k4: 460 against 471 s; lossy: 450 against 481 s; neither resolved) and
  # less than nu or the rollout ranker (docs/results.md § The shipped D-AS). Algorithm 1 for CD-AS:
  # --set planner.cdas.return_weight=1 --set planner.cdas.gain_weight=0 --set planner.lambda=0.1
eval:
  trials: 100  # test trials (seed 0); choices were made on seed 1
  max_measurements: 40
  policies: [das, cdas, eig, eig_bernoulli, ts, cast, random]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/8x8_J3k4_sigma0.0625_lossy_cs50
