# configs/eval/1x16_sigma0.0625_travel.yaml with a trajectory model that also sees the agent's cell
# (configs/train/1x16_sigma0.0625_travel_position_trajectory.yaml), so that its plans can learn to start near the agent,
# as the travel-aware teacher's do (beyond the paper). The return and distance models are the travel config's.
seed: 0
threads: 0  # 0 = all cores
grid: {rows: 1, cols: 16}
sensing: {sigma: 0.0625, fov_depth: 3}
targets: {k: 1}
team: {agents: 1, p_drop: 0.0, delay_s: 0.0}
cost: {speed_mps: 1.0, cell_size_m: 1.0, sensing_s: 0}
recovery: {rule: probability}
eig: {travel_weight: 0.05}  # eig_travel: the largest weight whose measurements stayed within one paired SE of the greedy EIG it extends, on tuning trials (seed 1, 200: 0.02 / 0.05 / 0.1 read -0.12 / +0.12 / +0.52 ± 0.15-0.21 measurements against eig and 5.1 / 4.9 / 4.1 s, eig 17.3 s)
cast: {depth: 2, rollouts: 5000, root: uniform}  # the paper's CAST settings
planner:  # D-AS / CD-AS: models trained on eig_travel episodes (configs/train/1x16_sigma0.0625_travel_*.yaml); the keys below are the base config's except lambda
  trajectory: checkpoints/1x16_sigma0.0625_travel_position_trajectory  # rho also sees the agent's cell (model.state: belief_position)
  return: checkpoints/1x16_sigma0.0625_travel_return
  distance: checkpoints/1x16_sigma0.0625_travel_distance
  samples: 1000  # every N from 100 to 10,000 is within about one SE in 1x16 (README sweep); 100 with 16 steps is the fast one
  steps: 16
  alpha: 10.0  # chosen on tuning trials (seed 1, 200 trials): alpha 3 / 10 gave 3.09 / 3.00 censored measurements (EIG 3.22)
  lambda: 1.0  # cdas only: return traded per metre of travel; chosen on tuning trials (seed 1, 200): lambda 0.3 / 1 / 3 / 10 gave 5.0 / 4.9 / 5.0 / 5.6 s (CAST 5.5, eig_travel 4.9, the travel config's CD-AS 5.7)
  guidance: posterior
eval:
  trials: 200  # test trials (seed 0); choices were made on seed 1
  max_measurements: 12  # good policies recover by T = 6-7; keeps `make demo` short
  policies: [cdas, das, eig, eig_travel, cast]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/1x16_sigma0.0625_travel_position
