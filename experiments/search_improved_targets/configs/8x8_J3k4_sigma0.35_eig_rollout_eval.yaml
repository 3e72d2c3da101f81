# Tuning trials (seed 1) of Algorithm 1 (nu ranks, no hand-built term) on the eig_rollout-trained models.
base: configs/eval/8x8_J3k4_sigma0.35.yaml
seed: 1
planner:
  trajectory: runs/lookahead/8x8_J3k4_sigma0.35_eig_rollout_trajectory
  return: runs/lookahead/8x8_J3k4_sigma0.35_eig_rollout_return
  das: {steps: 8, return_weight: 1.0, gain_weight: 0.0, rollout_weight: 0.0}
eval:
  trials: 50
  policies: [das, eig_bernoulli, eig_rollout]
  reference: eig_bernoulli
  out_dir: runs/lookahead/J3k4_s035_rollout_models_tune
