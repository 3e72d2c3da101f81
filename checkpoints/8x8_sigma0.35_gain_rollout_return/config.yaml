seed: 1
threads: 2
device: "cpu"
grid:
  rows: 1
  cols: 16
sensing:
  sigma: 0.0625
  fov_depth: 3
targets:
  k: 1
team:
  agents: 1
  p_drop: 0.0
  delay_s: 0.0
cost:
  speed_mps: 1.0
  cell_size_m: 1.0
  sensing_s: 0.0
recovery:
  rule: "probability"
eig:
  form: "gaussian"
  travel_weight: 0.1
  travel_form: ""
ts:
  cut: "relative"
  sampler: "bernoulli"
cast:
  depth: 2
  rollouts: 5000
  exploration: 1.0
  reward: "recovery"
  rollout_depth: 0
  root: "uniform"
  root_weight: 1.0
  cut: "absolute"
  reuse_tree: false
rollout:
  samples: 64
  horizon: 20
  candidates: 16
  draws: "belief"
  margin: 0.0
data:
  episodes: 1000
  steps: 16
  out: "datasets/episodes.h5"
  label_samples: 64
  policy: "eig"
  rollin_policy: ""
  rollin_steps: 0
label:
  sampler: "bernoulli"
windows:
  horizon: 10
  gamma: 0.99
  val_fraction: 0.1
model:
  return_arch: "gat"
  state: "belief_position_gain"
  unet:
    width: 16
    multipliers: [1, 2]
    time_dim: 16
    state_dim: 32
    groups: 8
  gat:
    dim: 32
    heads: 2
    layers: 1
    radius: 0
diffusion:
  steps: 64
  schedule: "cosine"
  clip: true
  prediction: "x0"
train:
  model: "return"
  data: "datasets/8x8_sigma0.35.h5"
  out: "checkpoints/8x8_sigma0.35_gain_rollout_return"
  steps: 2000
  batch: 128
  lr: 0.001
  weight_decay: 1e-04
  warmup: 100
  lr_min_ratio: 0.05
  grad_clip: 1.0
  ema_decay: 0.995
  ema_power: 0.0
  beta1: 0.9
  beta2: 0.999
  log_every: 50
  val_every: 250
  val_windows: 2048
  checkpoint_every: 500
  noise_return: false
  return_target: "rollout"
  target_alternatives: 3
  target_samples: 64
  target_horizon: 40
  target_k: 1
  target_centre: false
  target_episodes: 4000
  init: ""
  dist_timeout_s: 300.0
planner:
  trajectory: "checkpoints/1x16_sigma0.0625_trajectory"
  return: "checkpoints/1x16_sigma0.0625_return"
  distance: ""
  samples: 1000
  horizon: 0
  steps: 32
  sampler: "ancestral"
  eta: 0.0
  alpha: 10.0
  lambda: 0.0
  guidance: "posterior"
  n_guide_steps: 2
  t_stopgrad: 2
  workers: 1
  vote_top: 0
  return_weight: 1.0
  gain_weight: 0.0
  gain_form: "bernoulli"
  gain_discount: 1.0
  rollout_weight: 0.0
  das:
    steps: 0
    sampler: ""
    eta: -1.0
    alpha: -1.0
    return_weight: -1.0
    gain_weight: -1.0
    gain_discount: -1.0
    rollout_weight: -1.0
  cdas:
    steps: 0
    sampler: ""
    eta: -1.0
    alpha: -1.0
    return_weight: -1.0
    gain_weight: -1.0
    gain_discount: -1.0
    rollout_weight: -1.0
iql:
  checkpoint: "checkpoints/8x8_sigma0.0625_iql"
  hidden: [256, 256]
  expectile: 0.7
  temperature: 3.0
  max_weight: 100.0
  polyak: 0.005
  sample: false
diffusion_policy:
  checkpoint: "checkpoints/8x8_sigma0.0625_diffusion_policy"
  steps: 100
  n_action_steps: 1
diffuser:
  trajectory: "checkpoints/8x8_sigma0.0625_diffuser"
  value: "checkpoints/8x8_sigma0.0625_diffuser_value"
  samples: 64
  steps: 32
  scale: 10.0
  n_guide_steps: 2
  t_stopgrad: 2
eval:
  trials: 20
  max_measurements: 16
  policies: [eig, ts, random]
  out_dir: "runs/eval"
  plots: true
  stop_at_recovery: false
  cost_budget_s: 0.0
  reference: "eig"
limits:
  max_memory_mb: 8192
