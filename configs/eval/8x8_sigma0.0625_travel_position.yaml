# configs/eval/8x8_sigma0.0625_travel.yaml with a trajectory model that also sees the agent's cell
base: configs/base/eval.yaml
grid: {rows: 8, cols: 8}
sensing: {sigma: 0.0625}
targets: {k: 1}
team: {agents: 1}
cost: {sensing_s: 0.0}
eig: {travel_weight: 0.3}
planner:
  trajectory: checkpoints/8x8_sigma0.0625_travel_position_trajectory  # rho also sees the agent's cell (model.state: belief_position)
  return: checkpoints/8x8_sigma0.0625_travel_return
  distance: checkpoints/8x8_sigma0.0625_travel_distance
  samples: 200
  steps: 8
  lambda: 0.3
  das: {gain_weight: 1.0}  # ranker and steps chosen on tuning trials (docs/experiments/shipped_planners.md)
eval:
  max_measurements: 40
  policies: [cdas, das, eig, eig_travel, cast]
  out_dir: runs/eval/8x8_sigma0.0625_travel_position
