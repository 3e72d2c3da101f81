# 8x8 J3 k4 sigma 0.5 with rho reading the per-action gain maps, trained on the bernoulli-EIG episodes
# of the paper's recipe (docs/experiments/gain_inputs.md); nu as in the paper's recipe.
base: configs/eval/8x8_J3k4_sigma0.5.yaml
planner:
  trajectory: checkpoints/8x8_J3k4_sigma0.5_gain_trajectory
eval:
  policies: [das, eig_bernoulli, eig_rollout]
  out_dir: runs/eval/8x8_J3k4_sigma0.5_gain
