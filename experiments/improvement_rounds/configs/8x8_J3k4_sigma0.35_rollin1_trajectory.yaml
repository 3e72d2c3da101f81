# Roll-in round 1, 8x8 J = 3, k = 4, sigma = 0.35: fine-tunes round 0's rho (checkpoints/8x8_J3k4_sigma0.35_trajectory)
# on the 2000 teacher episodes of experiments/improvement_rounds/configs/8x8_J3k4_sigma0.35_rollin1_data.yaml (recorded after a D-AS roll-in):
# 2000 steps at lr 3e-4 (round 0: 8000 at 1e-3). The whole round: experiments/improvement_rounds/improvement_round.sh 8x8_J3k4_sigma0.35 1 rollin
base: configs/base/train.yaml
train:
  model: trajectory
  data: datasets/8x8_J3k4_sigma0.35_rollin1.h5
  out: checkpoints/8x8_J3k4_sigma0.35_trajectory_rollin1
  lr: 3e-04
  init: checkpoints/8x8_J3k4_sigma0.35_trajectory  # fine-tune round 0's weights
