# 8x8 grid, sigma = 0.0625, k = 1 target(s), J = 1 agent(s), sensing time c_s = 50 s.
seed: 0
threads: 0  # 0 = all cores
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.0625, fov_depth: 3}
targets: {k: 1}
team: {agents: 1, p_drop: 0.0, delay_s: 0.0}
cost: {speed_mps: 1.0, cell_size_m: 1.0, sensing_s: 50}
recovery: {rule: probability}
cast: {depth: 2, rollouts: 25000, root: uniform}  # the paper's CAST settings
planner:  # D-AS / CD-AS: shipped checkpoints of this setting
  trajectory: checkpoints/8x8_sigma0.0625_trajectory
  return: checkpoints/8x8_sigma0.0625_return
  distance: checkpoints/8x8_sigma0.0625_distance
  samples: 100
  steps: 8  # chosen on tuning trials (seed 1; D-AS 50, CD-AS 100): 8 steps within one paired SE of 32 (docs/bigger_areas.md)
  alpha: 3.0  # chosen on tuning trials (seed 1, 50 trials, 8 steps): alpha 3 / 10 gave 3.56 / 3.72 censored measurements (EIG 3.26)
  lambda: 0.1  # cdas only: return traded per metre of travel
  # CD-AS keeps Algorithm 1's nu - 0.1 * travel at c_s = 50 (stop 33): tuning trials (seed 1, 100): 158.3 s against 186.8 s for the plan gain - 0.02 * travel (+28.5 ± 12.5 for the gain)
  guidance: posterior
  das: {return_weight: 0, gain_weight: 1}  # D-AS ranks its plans by their information gain: level with nu on tuning trials (seed 1, 50: 3.44 against 3.56) and with the rollout ranker (tuning, and fresh seed-2 trials: 3.13 against 3.23, -0.10 +- 0.22), which costs more; CD-AS keeps nu - lambda * travel. Algorithm 1: --set planner.das.return_weight=1 --set planner.das.gain_weight=0
eval:
  trials: 100  # test trials (seed 0); choices were made on seed 1
  max_measurements: 40
  # With one agent D-AS, EIG and TS choose as at c_s = 0 (8x8_sigma0.0625.yaml has their rows).
  policies: [cdas, eig, eig_bernoulli, cast]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/8x8_sigma0.0625_cs50
