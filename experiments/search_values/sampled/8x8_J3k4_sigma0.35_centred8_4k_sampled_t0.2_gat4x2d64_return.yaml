# The sampled-alternatives nu (8 variants, temperature 0.2, 4,000 episodes) with a larger GAT:
# 4 heads, 2 layers, 64 features.
base: experiments/search_values/sampled/8x8_J3k4_sigma0.35_centred8_4k_sampled_t0.2_return.yaml
model:
  gat: {heads: 4, layers: 2, dim: 64}
train:
  out: runs/search_values/sampled/8x8_J3k4_sigma0.35_centred8_4k_sampled_t0.2_gat4x2d64_return
