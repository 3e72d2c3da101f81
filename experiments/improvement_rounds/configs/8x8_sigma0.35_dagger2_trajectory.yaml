# DAgger round 2, 8x8 sigma = 0.35: fine-tunes DAgger round 1's rho (checkpoints/8x8_sigma0.35_trajectory_dagger1) on the
# aggregate of round 1's data (20,000 teacher episodes and 2000 after a round-0 roll-in) and the 2000 teacher episodes
# recorded after a round-1 roll-in (experiments/improvement_rounds/configs/8x8_sigma0.35_dagger2_data.yaml): 2000 steps at a third of round 0's
# learning rate. The whole round: experiments/improvement_rounds/improvement_round.sh 8x8_sigma0.35 2 dagger
base: configs/base/train.yaml
train:
  model: trajectory
  data: datasets/8x8_sigma0.35_dagger2.h5
  out: checkpoints/8x8_sigma0.35_trajectory_dagger2
  lr: 3e-04
  init: checkpoints/8x8_sigma0.35_trajectory_dagger1  # fine-tune DAgger round 1's weights
