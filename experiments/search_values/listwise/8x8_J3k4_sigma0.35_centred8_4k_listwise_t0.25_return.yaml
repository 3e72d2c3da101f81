# As the control (8x8_J3k4_sigma0.35_centred8_4k_mse_return.yaml), with the listwise loss over each
# window's eight variants at temperature 0.25 (in units of the centred targets' standard deviation).
base: experiments/search_values/listwise/8x8_J3k4_sigma0.35_centred8_4k_mse_return.yaml
train:
  return_loss: listwise
  rank_temperature: 0.25
  out: runs/search_values/listwise/8x8_J3k4_sigma0.35_centred8_4k_listwise_t0.25_return
