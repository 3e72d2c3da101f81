# DAgger round 1, 8x8 sigma = 0.35: fine-tunes round 0's rho (checkpoints/8x8_sigma0.35_trajectory) on the aggregate of
# round 0's 20,000 teacher episodes (configs/data/8x8_sigma0.35.yaml) and the 2000 teacher episodes recorded after a D-AS
# roll-in (experiments/improvement_rounds/configs/8x8_sigma0.35_rollin1_data.yaml): 2000 steps at a third of round 0's learning rate.
# The whole round: experiments/improvement_rounds/improvement_round.sh 8x8_sigma0.35 1 dagger
base: configs/base/train.yaml
train:
  model: trajectory
  data: datasets/8x8_sigma0.35_dagger1.h5
  out: checkpoints/8x8_sigma0.35_trajectory_dagger1
  lr: 3e-04
  init: checkpoints/8x8_sigma0.35_trajectory  # fine-tune round 0's weights
