# 8x8 sigma 0.35 with rho and nu reading the per-action gain maps (docs/experiments/gain_inputs.md).
# D-AS is Algorithm 1 here: nu ranks the plans, no hand-built term.
base: configs/eval/8x8_sigma0.35.yaml
planner:
  trajectory: checkpoints/8x8_sigma0.35_gain_trajectory
  return: checkpoints/8x8_sigma0.35_gain_return
  das: {steps: 8, return_weight: 1.0, gain_weight: 0.0, rollout_weight: 0.0}
eval:
  policies: [das, eig_bernoulli, eig_rollout]
  out_dir: runs/eval/8x8_sigma0.35_gain
