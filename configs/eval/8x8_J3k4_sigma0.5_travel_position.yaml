# configs/eval/8x8_J3k4_sigma0.5.yaml with D-AS / CD-AS models trained on the travel-aware greedy EIG's episodes
# (eig_travel, bernoulli gain, 0.01 nats per second of travel; configs/data/8x8_J3k4_sigma0.5_eig_travel.yaml), rho also
# seeing the acting agent's cell (model.state: belief_position), so that CD-AS's proposals travel as little as that
# teacher's (beyond the paper). Only the keys below differ from the base config.
base: configs/eval/8x8_J3k4_sigma0.5.yaml
planner:  # D-AS / CD-AS: models trained on eig_travel episodes (configs/train/8x8_J3k4_sigma0.5_travel_*.yaml); the other keys are the base config's except lambda
  trajectory: checkpoints/8x8_J3k4_sigma0.5_travel_position_trajectory
  return: checkpoints/8x8_J3k4_sigma0.5_travel_return
  distance: checkpoints/8x8_J3k4_sigma0.5_travel_distance
  lambda: 0.3  # cdas only; chosen on tuning trials (seed 1, 100): lambda 0.1 / 0.3 / 1 / 3 gave 35.2 / 31.3 / 32.8 / 44.9 s and 37.6 / 37.9 / 45.6 / 36.9 team measurements (eig_travel 29.4 s, stop 34). Stop 35 ran out of time before the test trials
eval:
  policies: [cdas, eig, eig_bernoulli, eig_travel, cast]  # D-AS's rollout ranker is the slow one here; add das to run it on these models (not tuned for D-AS)
  out_dir: runs/eval/8x8_J3k4_sigma0.5_travel_position
