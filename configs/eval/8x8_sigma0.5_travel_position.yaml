# configs/eval/8x8_sigma0.5.yaml with D-AS / CD-AS models trained on the travel-aware greedy EIG's episodes (eig_travel,
# bernoulli gain, 0.02 nats per second of travel; configs/data/8x8_sigma0.5_eig_travel.yaml), rho also seeing the agent's
# cell (model.state: belief_position), so that CD-AS's proposals travel as little as that teacher's (beyond the paper).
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
planner:  # D-AS / CD-AS: models trained on eig_travel episodes (configs/train/8x8_sigma0.5_travel_*.yaml); the keys below are the base config's except lambda
  trajectory: checkpoints/8x8_sigma0.5_travel_position_trajectory
  return: checkpoints/8x8_sigma0.5_travel_return
  distance: checkpoints/8x8_sigma0.5_travel_distance
  samples: 100
  steps: 32
  alpha: 3.0  # chosen on tuning trials (seed 1, 50 trials): alpha 3 / 10 gave 12.58 / 13.22 censored measurements (EIG 13.26)
  lambda: 0.3  # cdas only: return traded per metre of travel; chosen on tuning trials (seed 1, 100): lambda 0.1 / 0.3 / 1 / 3 gave 18.9 / 15.2 / 16.7 / 22.5 s (CAST 20.3, eig_travel 9.7, the shipped CD-AS 26.4)
  guidance: posterior
  das: {steps: 8}  # D-AS samples with 8 steps (stop 31): within one paired SE of 32 on tuning trials (seed 1, 50: +0.76 +- 1.32 measurements); 32: --set planner.das.steps=0
  cdas: {steps: 8}  # CD-AS samples with 8 steps (stop 32): within one paired SE of 32 on tuning trials (seed 1, 100: +0.16 ± 1.07 measurements, +1.4 ± 2.1 s; the first 50 alone read +3.9 ± 2.8 s); 32: --set planner.cdas.steps=0
eval:
  trials: 100  # test trials (seed 0); choices were made on seed 1
  max_measurements: 40
  policies: [cdas, das, eig, eig_bernoulli, eig_travel, cast]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/8x8_sigma0.5_travel_position
