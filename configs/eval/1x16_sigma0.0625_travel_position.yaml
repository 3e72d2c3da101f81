# configs/eval/1x16_sigma0.0625_travel.yaml with a trajectory model that also sees the agent's cell
# (configs/train/1x16_sigma0.0625_travel_position_trajectory.yaml), so that its plans can learn to start near the agent,
# as the travel-aware teacher's do (beyond the paper). The return and distance models are the travel config's. Only the
# keys below differ from the base config.
base: configs/eval/1x16_sigma0.0625_travel.yaml
planner:
  trajectory: checkpoints/1x16_sigma0.0625_travel_position_trajectory  # rho also sees the agent's cell (model.state: belief_position)
  lambda: 1.0  # cdas only: return traded per metre of travel; chosen on tuning trials (seed 1, 200): lambda 0.3 / 1 / 3 / 10 gave 5.0 / 4.9 / 5.0 / 5.6 s (CAST 5.5, eig_travel 4.9, the travel config's CD-AS 5.7)
eval:
  out_dir: runs/eval/1x16_sigma0.0625_travel_position
