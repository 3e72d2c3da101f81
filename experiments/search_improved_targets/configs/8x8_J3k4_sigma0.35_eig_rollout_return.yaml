# nu on the eig_rollout episodes: regressed onto the returns of the search-improved teacher.
base: configs/train/8x8_J3k4_sigma0.35_return.yaml
train:
  data: datasets/8x8_J3k4_sigma0.35_eig_rollout.h5
  out: runs/lookahead/8x8_J3k4_sigma0.35_eig_rollout_return
