# configs/eval/8x8_sigma0.0625_travel.yaml with a trajectory model that also sees the agent's cell
# (configs/train/8x8_sigma0.0625_travel_position_trajectory.yaml), so that its plans can learn to start near the agent,
# as the travel-aware teacher's do (beyond the paper). The return and distance models are the travel config's. Only the
# keys below differ from the base config.
base: configs/eval/8x8_sigma0.0625_travel.yaml
planner:
  trajectory: checkpoints/8x8_sigma0.0625_travel_position_trajectory  # rho also sees the agent's cell (model.state: belief_position)
  lambda: 0.3  # cdas only: return traded per metre of travel; chosen on tuning trials (seed 1, 100; N 200, the travel config's): lambda 0.1 / 0.3 / 1 / 3 gave 2.7 / 2.6 / 2.7 / 2.7 s (CAST 3.0, eig_travel 2.6, the travel config's CD-AS 3.0)
eval:
  out_dir: runs/eval/8x8_sigma0.0625_travel_position
