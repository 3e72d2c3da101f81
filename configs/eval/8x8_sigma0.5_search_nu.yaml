# Algorithm 1 with a learned ranker: the gain-map rho samples, and nu, regressed onto the rollout
# values of each window's plans (trainers/README.md), alone ranks them: no hand-built term at
# decision time (docs/experiments/search_values.md).
base: configs/eval/8x8_sigma0.5_gain.yaml
planner:
  return: checkpoints/8x8_sigma0.5_gain_rollout_return
  das: {steps: 8, return_weight: 1.0, gain_weight: 0.0, rollout_weight: 0.0}
eval:
  policies: [das, eig_bernoulli, eig_rollout]
  out_dir: runs/eval/8x8_sigma0.5_search_nu
