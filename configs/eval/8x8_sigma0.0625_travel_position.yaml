# configs/eval/8x8_sigma0.0625_travel.yaml with a trajectory model that also sees the agent's cell
# (configs/train/8x8_sigma0.0625_travel_position_trajectory.yaml), so that its plans can learn to start near the agent,
# as the travel-aware teacher's do (beyond the paper). The return and distance models are the travel config's.
seed: 0
threads: 0  # 0 = all cores
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.0625, fov_depth: 3}
targets: {k: 1}
team: {agents: 1, p_drop: 0.0, delay_s: 0.0}
cost: {speed_mps: 1.0, cell_size_m: 1.0, sensing_s: 0}
recovery: {rule: probability}
eig: {travel_weight: 0.3}  # eig_travel: the weight of its episodes (configs/data/8x8_sigma0.0625_eig_travel.yaml, chosen on tuning trials)
cast: {depth: 2, rollouts: 25000, root: uniform}  # the paper's CAST settings
planner:  # D-AS / CD-AS: models trained on eig_travel episodes (configs/train/8x8_sigma0.0625_travel_*.yaml); the keys below are the base config's, not tuned again
  trajectory: checkpoints/8x8_sigma0.0625_travel_position_trajectory  # rho also sees the agent's cell (model.state: belief_position)
  return: checkpoints/8x8_sigma0.0625_travel_return
  distance: checkpoints/8x8_sigma0.0625_travel_distance
  samples: 200  # the travel config's (chosen there on tuning and fresh trials), not tuned again
  steps: 8  # chosen on tuning trials (seed 1; D-AS 50, CD-AS 100): 8 steps within one paired SE of 32 (docs/bigger_areas.md)
  alpha: 3.0  # chosen on tuning trials (seed 1, 50 trials, 8 steps): alpha 3 / 10 gave 3.56 / 3.72 censored measurements (EIG 3.26)
  lambda: 0.3  # cdas only: return traded per metre of travel; chosen on tuning trials (seed 1, 100; N 200): lambda 0.1 / 0.3 / 1 / 3 gave 2.7 / 2.6 / 2.7 / 2.7 s (CAST 3.0, eig_travel 2.6, the travel config's CD-AS 3.0)
  guidance: posterior
  das: {return_weight: 0, gain_weight: 1}  # D-AS ranks its plans by their information gain: level with nu on tuning trials (seed 1, 50: 3.44 against 3.56) and with the rollout ranker (tuning, and fresh seed-2 trials: 3.13 against 3.23, -0.10 +- 0.22), which costs more; CD-AS keeps nu - lambda * travel. Algorithm 1: --set planner.das.return_weight=1 --set planner.das.gain_weight=0
# The learned baselines, each trained on this setting's EIG episodes (configs/train/8x8_sigma0.0625_*.yaml).
iql: {checkpoint: checkpoints/8x8_sigma0.0625_iql, sample: false}
diffusion_policy: {checkpoint: checkpoints/8x8_sigma0.0625_diffusion_policy, steps: 100, n_action_steps: 1}
diffuser:
  trajectory: checkpoints/8x8_sigma0.0625_diffuser
  value: checkpoints/8x8_sigma0.0625_diffuser_value
  samples: 64
  steps: 32
  scale: 10.0
  n_guide_steps: 2
  t_stopgrad: 2
eval:
  trials: 100  # test trials (seed 0); choices were made on seed 1
  max_measurements: 40
  # The learned baselines' sigma = 1/16 models had 5000 episodes and smaller budgets than rho (the
  # sigma = 0.2 ones were retrained to match): add them with --set eval.policies=[..., iql, diffusion_policy, diffuser].
  policies: [cdas, das, eig, eig_travel, cast]
  reference: eig
  stop_at_recovery: true  # censored metrics exact; the curve counts a recovery as kept
  out_dir: runs/eval/8x8_sigma0.0625_travel_position
