# 8x8 grid, sigma = 0.5, k = 1 target(s), J = 1 agent(s), sensing time c_s = 0 s: one look does not decide.
seed: 0
threads: 0  # 0 = all cores
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.5, fov_depth: 3}
targets: {k: 1}
team: {agents: 1, p_drop: 0.0, delay_s: 0.0}
cost: {speed_mps: 1.0, cell_size_m: 1.0, sensing_s: 0}
recovery: {rule: probability}
eig: {travel_form: bernoulli, travel_weight: 0.02}  # eig_travel: the largest weight whose measurements stayed within one paired SE of the greedy EIG it extends, on tuning trials (seed 1, 100: 0.005 / 0.01 / 0.02 / 0.05 read +0.59 / +0.65 / +0.49 / +2.78 ± 0.78-1.13 measurements against eig_bernoulli and 13.8 / 12.2 / 9.7 / 5.8 s, eig_bernoulli 20.0 s)
cast: {depth: 2, rollouts: 25000, root: uniform}  # the paper's CAST settings
rollout: {draws: targets, samples: 256, horizon: 40, candidates: 16}  # eig_rollout: chosen on tuning trials (seed 1) of 8x8 sigma 0.35 (docs/results.md)
planner:  # D-AS / CD-AS: models trained on this setting's own episodes (configs/train/8x8_sigma0.5_*.yaml)
  trajectory: checkpoints/8x8_sigma0.5_trajectory
  return: checkpoints/8x8_sigma0.5_return
  distance: checkpoints/8x8_sigma0.5_distance
  samples: 100
  steps: 32
  alpha: 3.0  # chosen on tuning trials (seed 1, 50 trials): alpha 3 / 10 gave 12.58 / 13.22 censored measurements (EIG 13.26)
  lambda: 0.1  # cdas only: return traded per metre of travel
  guidance: posterior
  das: {steps: 8}  # D-AS samples with 8 steps (stop 31): within one paired SE of 32 on tuning trials (seed 1, 50: +0.76 +- 1.32 measurements); 32: --set planner.das.steps=0
  cdas: {steps: 8}  # CD-AS samples with 8 steps (stop 32): within one paired SE of 32 on tuning trials (seed 1, 100: +0.16 ± 1.07 measurements, +1.4 ± 2.1 s; the first 50 alone read +3.9 ± 2.8 s); 32: --set planner.cdas.steps=0
eval:
  trials: 100  # test trials (seed 0); choices were made on seed 1
  max_measurements: 40
  policies: [das, cdas, eig, eig_bernoulli, eig_travel, eig_rollout, ts, cast, random]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/8x8_sigma0.5
