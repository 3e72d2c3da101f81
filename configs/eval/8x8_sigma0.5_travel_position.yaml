base: configs/base/eval.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.5}
targets: {k: 1}
team: {agents: 1}
cost: {sensing_s: 0.0}
eig: {travel_weight: 0.02, travel_form: bernoulli}
rollout: {samples: 256, horizon: 40, draws: targets}  # eig_rollout: chosen on tuning trials (docs/experiments/rankers.md)
planner:
  trajectory: checkpoints/8x8_sigma0.5_travel_position_trajectory
  return: checkpoints/8x8_sigma0.5_travel_return
  distance: checkpoints/8x8_sigma0.5_travel_distance
  lambda: 0.3
  das: {steps: 8, return_weight: -1.0}  # ranker and steps chosen on tuning trials (docs/experiments/shipped_planners.md)
  cdas: {steps: 8}  # chosen on tuning trials (docs/experiments/shipped_planners.md)
eval:
  max_measurements: 40
  policies: [cdas, das, eig, eig_bernoulli, eig_travel, cast]
  out_dir: runs/eval/8x8_sigma0.5_travel_position
