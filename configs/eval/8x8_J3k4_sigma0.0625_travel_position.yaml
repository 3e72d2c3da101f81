# configs/eval/8x8_J3k4_sigma0.0625.yaml with D-AS / CD-AS models trained on the travel-aware greedy EIG's episodes
# (eig_travel, 0.3 nats per second of travel; configs/data/8x8_J3k4_sigma0.0625_eig_travel.yaml), rho also seeing the
# acting agent's cell (model.state: belief_position), so that CD-AS's proposals travel as little as that teacher's
# (beyond the paper). Only the keys below differ from the base config.
base: configs/eval/8x8_J3k4_sigma0.0625.yaml
planner:  # D-AS / CD-AS: models trained on eig_travel episodes (configs/train/8x8_J3k4_sigma0.0625_travel_*.yaml); the other keys are the base config's except lambda
  trajectory: checkpoints/8x8_J3k4_sigma0.0625_travel_position_trajectory
  return: checkpoints/8x8_J3k4_sigma0.0625_travel_return
  distance: checkpoints/8x8_J3k4_sigma0.0625_travel_distance
  lambda: 1.0  # cdas only: return traded per metre of travel; chosen on tuning trials (seed 1, 100): lambda 0.1 / 0.3 / 1 / 3 gave 12.3 / 10.8 / 9.4 / 10.5 s (CAST 3.8, eig_travel 8.1, the shipped CD-AS 14.1)
eval:
  policies: [cdas, eig, eig_travel, cast]  # D-AS's rollout ranker is the slow one here; add das to run it on these models (not tuned for D-AS)
  out_dir: runs/eval/8x8_J3k4_sigma0.0625_travel_position
