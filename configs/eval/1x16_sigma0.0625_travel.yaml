# 1x16 grid, sigma = 0.0625, k = 1 target(s), J = 1 agent(s), sensing time c_s = 0 s: configs/eval/1x16_sigma0.0625.yaml
# with D-AS / CD-AS models trained on the travel-aware greedy EIG's episodes (eig_travel, 0.05 nats per second of travel)
# instead of EIG's (beyond the paper). Only the keys below differ from the base config.
base: configs/eval/1x16_sigma0.0625.yaml
planner:  # D-AS / CD-AS: models trained on eig_travel episodes (configs/train/1x16_sigma0.0625_travel_*.yaml); the other keys are the base config's except lambda
  trajectory: checkpoints/1x16_sigma0.0625_travel_trajectory
  return: checkpoints/1x16_sigma0.0625_travel_return
  distance: checkpoints/1x16_sigma0.0625_travel_distance
  lambda: 3.0  # cdas only: return traded per metre of travel; chosen on tuning trials (seed 1, 200): lambda 0.1 / 1 / 3 gave 6.4 / 6.0 / 5.7 s (CAST 5.5, eig_travel 4.9, the shipped CD-AS 6.5)
eval:
  policies: [cdas, das, eig, eig_travel, cast]
  out_dir: runs/eval/1x16_sigma0.0625_travel
