# Improvement round 1, 8x8 J = 3, k = 4, sigma = 1/16: fine-tunes round 0's rho (checkpoints/8x8_J3k4_sigma0.0625_trajectory) on the D-AS
# episodes of experiments/improvement_rounds/configs/8x8_J3k4_sigma0.0625_round1_data.yaml that `cdas select` kept, with 2000 of the teacher's appended. 2000 steps at a
# third of round 0's learning rate. The whole round: experiments/improvement_rounds/improvement_round.sh 8x8_J3k4_sigma0.0625 1
base: configs/base/train.yaml
train:
  model: trajectory
  data: datasets/8x8_J3k4_sigma0.0625_round1_kept.h5
  out: checkpoints/8x8_J3k4_sigma0.0625_trajectory_round1
  lr: 3e-04
  init: checkpoints/8x8_J3k4_sigma0.0625_trajectory  # fine-tune round 0's weights
