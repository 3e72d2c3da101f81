# Improvement round 1, 8x8 sigma = 0.35: fine-tunes round 0's rho (checkpoints/8x8_sigma0.35_trajectory) on the D-AS
# episodes of experiments/improvement_rounds/configs/8x8_sigma0.35_round1_data.yaml that `cdas select` kept, with 2000 of the teacher's appended. 2000 steps at a
# third of round 0's learning rate. The whole round: experiments/improvement_rounds/improvement_round.sh 8x8_sigma0.35 1
base: configs/base/train.yaml
train:
  model: trajectory
  data: datasets/8x8_sigma0.35_round1_kept.h5
  out: checkpoints/8x8_sigma0.35_trajectory_round1
  lr: 3e-04
  init: checkpoints/8x8_sigma0.35_trajectory  # fine-tune round 0's weights
