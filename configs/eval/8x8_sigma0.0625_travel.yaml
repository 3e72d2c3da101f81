# 8x8 grid, sigma = 0.0625, k = 1 target(s), J = 1 agent(s), sensing time c_s = 0 s: configs/eval/8x8_sigma0.0625.yaml
# with D-AS / CD-AS models trained on the travel-aware greedy EIG's episodes (eig_travel, 0.3 nats per second of travel)
# instead of EIG's, so that the plans CD-AS ranks travel as little as that teacher (beyond the paper). Only the keys
# below differ from the base config.
base: configs/eval/8x8_sigma0.0625.yaml
planner:  # D-AS / CD-AS: models trained on eig_travel episodes (configs/train/8x8_sigma0.0625_travel_*.yaml); the other keys are the base config's, not tuned again
  trajectory: checkpoints/8x8_sigma0.0625_travel_trajectory
  return: checkpoints/8x8_sigma0.0625_travel_return
  distance: checkpoints/8x8_sigma0.0625_travel_distance
  samples: 200  # cdas: chosen on tuning trials (seed 1, 100; lambda 1): N 100 / 200 / 400 gave 3.4 / 3.0 / 2.8 s; 200 and 400 read level there (-0.2 ± 0.2) and on fresh seed-2 trials (3.4 / 3.2 s, -0.2 ± 0.2), so the cheaper one ships (186 / 445 ms a decision, cdas bench, idle machine)
  lambda: 1.0  # cdas only: return traded per metre of travel; chosen on tuning trials (seed 1, 100): lambda 0.1 / 0.3 / 1 / 3 / 10 gave 4.7 / 3.6 / 3.4 / 3.5 / 3.7 s (CAST 3.0, eig_travel 2.6)
eval:
  policies: [cdas, das, eig, eig_travel, cast]
  out_dir: runs/eval/8x8_sigma0.0625_travel
