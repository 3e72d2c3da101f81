# configs/eval/8x8_sigma0.5.yaml with D-AS / CD-AS models trained on the travel-aware greedy EIG's episodes (eig_travel,
# bernoulli gain, 0.02 nats per second of travel; configs/data/8x8_sigma0.5_eig_travel.yaml), rho also seeing the agent's
# cell (model.state: belief_position), so that CD-AS's proposals travel as little as that teacher's (beyond the paper).
# Only the keys below differ from the base config.
base: configs/eval/8x8_sigma0.5.yaml
planner:  # D-AS / CD-AS: models trained on eig_travel episodes (configs/train/8x8_sigma0.5_travel_*.yaml); the other keys are the base config's except lambda
  trajectory: checkpoints/8x8_sigma0.5_travel_position_trajectory
  return: checkpoints/8x8_sigma0.5_travel_return
  distance: checkpoints/8x8_sigma0.5_travel_distance
  lambda: 0.3  # cdas only: return traded per metre of travel; chosen on tuning trials (seed 1, 100): lambda 0.1 / 0.3 / 1 / 3 gave 18.9 / 15.2 / 16.7 / 22.5 s (CAST 20.3, eig_travel 9.7, the shipped CD-AS 26.4)
eval:
  policies: [cdas, das, eig, eig_bernoulli, eig_travel, cast]
  out_dir: runs/eval/8x8_sigma0.5_travel_position
